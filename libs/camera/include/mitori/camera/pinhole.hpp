// A depth camera's pinhole model and frames, for the camera service that renders and the
// perception service that back-projects. Pure: Eigen only.
//
// Camera (optical) frame, as in ROS and OpenCV: origin at the centre of projection, +z along
// the optical axis (the viewing direction), +x to the right of the image, +y down the image.
// Pixel (u, v) is column u, row v; its centre is at the integer coordinates (u, v), so the
// image covers [-0.5, width - 0.5] x [-0.5, height - 0.5] and a centred principal point is
// ((width - 1) / 2, (height - 1) / 2). A point (x, y, z) of the camera frame, z > 0, projects to
//     u = fx * x / z + cx,   v = fy * y / z + cy        (the PinholeIntrinsics of sensing.idl)
// Depth is z, the distance along the optical axis, not the length of the ray.
// A camera's pose is world_T_camera: it maps camera-frame coordinates to world coordinates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <string>

namespace mitori::camera {

struct Intrinsics {
  uint32_t width = 0;  // pixels
  uint32_t height = 0;
  double fx = 0;  // focal lengths, pixels
  double fy = 0;
  double cx = 0;  // principal point, pixels (pixel centres at integers)
  double cy = 0;

  // Square pixels (fx = fy) with the principal point at the image centre, the focal length
  // chosen so the image spans horizontal_fov_rad: fx = (width / 2) / tan(fov / 2).
  // Does not validate: call problem() on the result (a zero size or a fov outside (0, pi)
  // gives values problem() rejects).
  static Intrinsics from_fov(uint32_t width, uint32_t height, double horizontal_fov_rad);

  // Empty if usable; otherwise why not: a zero size, a non-finite or non-positive focal
  // length, a non-finite principal point or one outside the image.
  std::string problem() const;

  size_t pixel_count() const { return static_cast<size_t>(width) * height; }

  // The point of the camera frame at depth z_m (along the optical axis) seen by pixel (u, v).
  Eigen::Vector3d back_project(double u, double v, double z_m) const {
    return {(u - cx) / fx * z_m, (v - cy) / fy * z_m, z_m};
  }
  // Pixel coordinates of a camera-frame point with z > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& camera_p) const {
    return {fx * camera_p.x() / camera_p.z() + cx, fy * camera_p.y() / camera_p.z() + cy};
  }
};

// world_T_camera of a camera at eye_world looking at target_world, its image "up" (-y) as
// close to up_world as possible. Throws std::invalid_argument if eye and target coincide or
// the viewing direction is parallel to up_world.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye_world, const Eigen::Vector3d& target_world,
                          const Eigen::Vector3d& up_world);

}  // namespace mitori::camera
