// The thesis experiment's models for tests (the test target defines MITORI_MODELS_DIR), loaded
// once, and poses written as a position and a rotation vector.
#pragma once

#include <Eigen/Geometry>

#include <string>

#include "mitori/contact/polyhedron.hpp"

namespace mitori::testing {

inline const contact::Polyhedron& peg_model() {
  static const contact::Polyhedron p = contact::Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/peg.off");
  return p;
}

inline const contact::Polyhedron& block_model() {
  static const contact::Polyhedron b = contact::Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/block.off");
  return b;
}

inline Eigen::Isometry3d pose(const Eigen::Vector3d& position,
                              const Eigen::Vector3d& rotation_vector = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  if (rotation_vector.norm() > 0)
    p.linear() = Eigen::AngleAxisd(rotation_vector.norm(), rotation_vector.normalized()).toRotationMatrix();
  p.translation() = position;
  return p;
}

}  // namespace mitori::testing
