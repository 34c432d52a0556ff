#include "mitori/perception/separation.hpp"

#include <algorithm>

#include "mitori/contact/solid.hpp"

namespace mitori::perception {

namespace {

using V = Eigen::Vector3d;

bool within(const V& p, const contact::Box& box) {
  return (p.array() > box.low.array()).all() && (p.array() < box.high.array()).all();
}

}  // namespace

Separation::Separation(const contact::Polyhedron& moving, const contact::Polyhedron& fixed, double spacing)
    : moving_(moving),
      fixed_(fixed),
      moving_samples_(contact::edge_samples(moving, spacing)),
      fixed_samples_(contact::edge_samples(fixed, spacing)) {}

std::vector<Overlap> Separation::overlaps(const Eigen::Isometry3d& world_T_moving,
                                          const Eigen::Isometry3d& world_T_fixed, double allowed_m) const {
  std::vector<Overlap> out;
  const Eigen::Isometry3d fixed_T_moving = world_T_fixed.inverse() * world_T_moving;
  for (const V& s : moving_samples_) {
    const V p = fixed_T_moving * s;
    if (!within(p, fixed_.box()) || !fixed_.contains(p)) continue;
    const auto surface = fixed_.closest_surface_point(p);
    if (surface.distance > allowed_m)
      out.push_back({world_T_moving * s, world_T_fixed.linear() * surface.normal, surface.distance - allowed_m});
  }
  const Eigen::Isometry3d moving_T_fixed = fixed_T_moving.inverse();
  for (const V& s : fixed_samples_) {
    const V p = moving_T_fixed * s;
    if (!within(p, moving_.box()) || !moving_.contains(p)) continue;
    // The moving part's surface point nearest the intruding point has to pass it: pushed
    // inward, against its own normal.
    const auto surface = moving_.closest_surface_point(p);
    if (surface.distance > allowed_m)
      out.push_back(
          {world_T_moving * surface.point, -(world_T_moving.linear() * surface.normal), surface.distance - allowed_m});
  }
  return out;
}

double Separation::deepest(const Eigen::Isometry3d& world_T_moving, const Eigen::Isometry3d& world_T_fixed) const {
  double d = 0.0;
  for (const auto& o : overlaps(world_T_moving, world_T_fixed, 0.0)) d = std::max(d, o.depth);
  return d;
}

}  // namespace mitori::perception
