#include "mitori/world/execution_scenario.hpp"

#include <algorithm>
#include <cstdio>
#include <random>

namespace mitori::world {

Eigen::Isometry3d Scenario::grasp_error() const {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.translation() = grasp_offset_m;
  if (grasp_rotation_rad.norm() > 0)
    e.linear() = Eigen::AngleAxisd(grasp_rotation_rad.norm(), grasp_rotation_rad.normalized()).toRotationMatrix();
  return e;
}

std::string Scenario::describe() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "hole %+.2f %+.2f mm, grasp %.2f mm %.2f deg", hole_shift_m.x() * 1e3,
                hole_shift_m.y() * 1e3, grasp_offset_m.norm() * 1e3, grasp_rotation_rad.norm() * 180 / M_PI);
  return buf;
}

Scenario draw_scenario(uint64_t seed, const ErrorBounds& b) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scenario s;
  s.seed = seed;
  Eigen::Vector2d d;
  do d = Eigen::Vector2d(u(rng), u(rng));
  while (d.norm() > 1.0);
  s.hole_shift_m = d * b.hole_m;
  Eigen::Vector3d p;
  do p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  while (p.norm() > 1.0);
  s.grasp_offset_m = p * b.grasp_offset_m;
  Eigen::Vector3d axis;
  do axis = Eigen::Vector3d(u(rng), u(rng), u(rng));
  while (axis.norm() > 1.0 || axis.norm() < 1e-3);
  s.grasp_rotation_rad = axis.normalized() * (0.5 * (u(rng) + 1.0) * b.grasp_angle_rad);
  return s;
}

std::string PegPlacement::describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "peg %.1f mm above the hole's bottom, %.1f mm off its axis, tilted %.1f deg",
                depth_error_m * 1e3, lateral_error_m * 1e3, tilt_rad * 180 / M_PI);
  return buf;
}

PegPlacement placement(const PairGeometry& g, const Eigen::Isometry3d& p, const PlacementTolerance& tol) {
  PegPlacement r;
  r.depth_error_m = p.translation().z() - g.hole_bottom_z_m;
  r.lateral_error_m = (p.translation().head<2>() - g.hole_centre_m).norm();
  r.tilt_rad = std::acos(std::clamp(p.linear().col(2).z(), -1.0, 1.0));
  r.at_bottom = std::abs(r.depth_error_m) <= tol.depth_m && r.tilt_rad <= tol.tilt_rad &&
                r.lateral_error_m <= std::max(g.hole_half_x_m, g.hole_half_y_m);
  return r;
}

}  // namespace mitori::world
