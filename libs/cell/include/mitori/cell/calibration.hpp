// A depth camera's calibration: its intrinsics and its full extrinsic pose, from one file that
// the camera service (which renders from it) and perception (which back-projects with it) share.
//
//   intrinsics:            # pixels, the pinhole model of mitori/camera/pinhole.hpp
//     width: 280
//     height: 200
//     fx: 383.53
//     fy: 383.53
//     cx: 139.5
//     cy: 99.5
//   world_T_camera:        # the optical frame (x right, y down the image, z along the view)
//     position_m: [0.22, -0.36, 0.60]                 # in the world
//     orientation_xyzw: [0.87, -0.25, 0.12, -0.41]    # unit quaternion, world from camera
#pragma once

#include <Eigen/Geometry>

#include <filesystem>

#include "mitori/camera/pinhole.hpp"
#include "mitori/cell/cell_files.hpp"

namespace mitori::cell {

struct CameraCalibration {
  camera::Intrinsics intrinsics;
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
};

// Reads and checks a calibration file (exactly the keys above; intrinsics as
// Intrinsics::problem() accepts them; the quaternion of unit length within 1e-3, then
// normalised). Throws FileError naming the file, line, field and value.
CameraCalibration load_calibration(const std::filesystem::path& file);

// A file of the six intrinsics keys alone (a recording's intrinsics.yaml), checked as above.
camera::Intrinsics load_intrinsics(const std::filesystem::path& file);

}  // namespace mitori::cell
