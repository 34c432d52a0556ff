// Shared fixtures of the depth camera tests: the shipped models, poses, the thesis camera and
// the experiment's scene (table, holed block, peg above the hole).
#pragma once

#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/camera/pinhole.hpp"
#include "mitori/depth_camera/depth_renderer.hpp"
#include "mitori/depth_camera/shapes.hpp"
#include "support/peg_in_hole.hpp"

namespace mitori::depth_camera::test {

inline const contact::Polyhedron& peg() { return testing::peg_model(); }
inline const contact::Polyhedron& block() { return testing::block_model(); }

inline Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

inline Eigen::Isometry3d at(double x, double y, double z, const Eigen::Vector3d& axis, double angle_rad) {
  Eigen::Isometry3d t = at(x, y, z);
  t.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  return t;
}

// The thesis sensor's 280 x 200 mode, about 46 degrees wide (f = 331 px).
inline camera::Intrinsics thesis_intrinsics() { return camera::Intrinsics::from_fov(280, 200, 0.8); }
inline camera::Intrinsics vga_intrinsics() { return camera::Intrinsics::from_fov(640, 480, 0.8); }

constexpr double kTableThickness = 0.03;

struct ExperimentScene {
  int table = -1;
  int block = -1;
  int peg = -1;
};

// A 2 m x 2 m table with its top at world z = 0, the holed block on it at the origin and
// the peg tilted 20 degrees, its tip 50 mm above the hole.
inline ExperimentScene add_experiment(DepthRenderer& renderer) {
  ExperimentScene s;
  s.table = renderer.add_object(make_box(2.0, 2.0, kTableThickness, "table"), at(0, 0, -kTableThickness));
  s.block = renderer.add_object(block(), at(0, 0, 0));
  s.peg = renderer.add_object(peg(), at(0.01, 0.0, 0.11, Eigen::Vector3d::UnitY(), 0.35));
  return s;
}

// The camera 0.8 m from the block, looking down at it from the side, as over a work table.
inline Eigen::Isometry3d experiment_camera() {
  return camera::look_at(Eigen::Vector3d(0.25, -0.45, 0.6), Eigen::Vector3d(0, 0, 0.04), Eigen::Vector3d::UnitZ());
}

}  // namespace mitori::depth_camera::test
