#include "mitori/camera/pinhole.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace mitori::camera {

Intrinsics Intrinsics::from_fov(uint32_t width, uint32_t height, double horizontal_fov_rad) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  const bool fov_ok = horizontal_fov_rad > 0 && horizontal_fov_rad < std::numbers::pi;
  const double f =
      fov_ok ? (width / 2.0) / std::tan(horizontal_fov_rad / 2.0) : std::numeric_limits<double>::quiet_NaN();
  k.fx = f;
  k.fy = f;
  k.cx = (static_cast<double>(width) - 1.0) / 2.0;
  k.cy = (static_cast<double>(height) - 1.0) / 2.0;
  return k;
}

std::string Intrinsics::problem() const {
  std::ostringstream why;
  if (width == 0 || height == 0) {
    why << "image size " << width << " x " << height << " has no pixels";
  } else if (!std::isfinite(fx) || !(fx > 0)) {
    why << "fx = " << fx << " must be finite and positive";
  } else if (!std::isfinite(fy) || !(fy > 0)) {
    why << "fy = " << fy << " must be finite and positive";
  } else if (!std::isfinite(cx) || cx < -0.5 || cx > width - 0.5) {
    why << "cx = " << cx << " lies outside the image [-0.5, " << width - 0.5 << "]";
  } else if (!std::isfinite(cy) || cy < -0.5 || cy > height - 0.5) {
    why << "cy = " << cy << " lies outside the image [-0.5, " << height - 0.5 << "]";
  }
  return why.str();
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye_world, const Eigen::Vector3d& target_world,
                          const Eigen::Vector3d& up_world) {
  const Eigen::Vector3d forward = target_world - eye_world;
  if (!forward.allFinite() || !up_world.allFinite() || forward.norm() < 1e-12)
    throw std::invalid_argument("look_at: eye and target must be finite and distinct");
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d right = z.cross(up_world);
  if (right.norm() < 1e-9 * up_world.norm() || up_world.norm() < 1e-12)
    throw std::invalid_argument("look_at: the viewing direction is parallel to up");
  const Eigen::Vector3d x = right.normalized();
  const Eigen::Vector3d y = z.cross(x);  // down in the image
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
  world_T_camera.linear().col(0) = x;
  world_T_camera.linear().col(1) = y;
  world_T_camera.linear().col(2) = z;
  world_T_camera.translation() = eye_world;
  return world_T_camera;
}

}  // namespace mitori::camera
