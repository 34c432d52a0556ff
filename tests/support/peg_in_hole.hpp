// The thesis experiment's models for tests (the test target defines MITORI_MODELS_DIR), loaded
// once, and poses written as a position and a rotation vector.
#pragma once

#include <Eigen/Geometry>

#include <map>
#include <string>

#include "mitori/contact/polyhedron.hpp"

namespace mitori::testing {

// `file` (peg.off, block.off) of the catalogue's pair `pair`, a folder of models/ beside the
// thesis's; loaded once.
inline const contact::Polyhedron& catalogue_model(const std::string& pair, const std::string& file) {
  static std::map<std::string, contact::Polyhedron> loaded;
  const std::string path = std::string(MITORI_MODELS_DIR) + "/../" + pair + "/" + file;
  auto it = loaded.find(path);
  if (it == loaded.end()) it = loaded.emplace(path, contact::Polyhedron::load(path)).first;
  return it->second;
}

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
