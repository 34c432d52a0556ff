// Where the robot cell's parts stand in the world: the arm's base and the environment object
// (the holed block, the task frame), from one file that every service placing them shares (the
// demonstration world and the simulated robot cell put the block there, the executor believes
// it there, the arm starts above it).
//
//   arm_base_m: [-0.55, 0.0, 0.0]     # the arm base's origin in the world (its axes are the world's)
//   environment:
//     position_m: [0.0, 0.0, 0.0]     # the environment object's origin, on the table (z = 0)
//     yaw_rad: 0.0                    # about the world's z axis, -pi to pi
#pragma once

#include <Eigen/Geometry>

#include <filesystem>

#include "mitori/cell/cell_files.hpp"

namespace mitori::cell {

struct CellGeometry {
  Eigen::Vector3d world_p_arm_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d world_p_environment_m = Eigen::Vector3d::Zero();
  double environment_yaw_rad = 0.0;

  Eigen::Isometry3d world_T_environment() const {
    return Eigen::Translation3d(world_p_environment_m) *
           Eigen::AngleAxisd(environment_yaw_rad, Eigen::Vector3d::UnitZ());
  }
};

// Reads and checks a cell file (exactly the keys above, positions within 10 m of the world's
// origin). Throws FileError naming the file, line, field and value.
CellGeometry load_cell_geometry(const std::filesystem::path& file);

}  // namespace mitori::cell
