// The execution experiment's initial errors, which the demonstration did not have, and how
// the peg's end is judged: shared by the world's execution mode (over DDS) and the offline
// execution report, so both draw and judge alike. Pure: Eigen.
#pragma once

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <string>

#include "mitori/world/geometry.hpp"

namespace mitori::world {

// The bounds: up to 2 mm and 2 degrees in the grasp, up to 2 mm of the hole's position.
struct ErrorBounds {
  double hole_m = 0.002;
  double grasp_offset_m = 0.002;
  double grasp_angle_rad = 2.0 * M_PI / 180.0;
};

struct Scenario {
  uint64_t seed = 0;
  Eigen::Vector2d hole_shift_m = Eigen::Vector2d::Zero();        // the block's true x, y minus the believed
  Eigen::Vector3d grasp_offset_m = Eigen::Vector3d::Zero();      // the peg's true place in the hand, its frame
  Eigen::Vector3d grasp_rotation_rad = Eigen::Vector3d::Zero();  // rotation vector, peg frame

  Eigen::Isometry3d grasp_error() const;  // true tcp_T_peg = believed * grasp_error()
  std::string describe() const;
};

// Uniform within the bounds: the hole shift in a disc, the grasp offset in a ball, the grasp
// rotation about a uniformly random axis by an angle uniform up to the bound.
Scenario draw_scenario(uint64_t seed, const ErrorBounds& bounds);

struct PegPlacement {
  double depth_error_m = 0;    // the peg's bottom above the hole's bottom
  double lateral_error_m = 0;  // off the hole's axis
  double tilt_rad = 0;
  bool at_bottom = false;  // within the tolerances, inside the hole

  std::string describe() const;  // "peg 0.1 mm above the hole's bottom, 0.3 mm off its axis, tilted 0.2 deg"
};

struct PlacementTolerance {
  double depth_m = 0.001;
  double tilt_rad = 2.0 * M_PI / 180.0;
};

// Where the peg stands in the block's frame, judged against the hole.
PegPlacement placement(const PairGeometry& geometry, const Eigen::Isometry3d& block_T_peg,
                       const PlacementTolerance& tolerance = {});

}  // namespace mitori::world
