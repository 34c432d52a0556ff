#include "mitori/perception/free_space.hpp"

#include <algorithm>
#include <limits>

#include "mitori/contact/solid.hpp"

namespace mitori::perception {

using V = Eigen::Vector3d;

RayCaster::RayCaster(const contact::Polyhedron& model, const Eigen::Isometry3d& world_T_model, const V& camera)
    : model_(model), model_T_world_(world_T_model.inverse()), camera_(model_T_world_ * camera) {
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const auto& face = model.faces[f];
    if (face.normal.dot(camera_) > face.offset) front_faces_.push_back(f);
  }
  const auto box = contact::bounding_box(model);
  centre_ = (box.low + box.high) / 2;
  radius_ = (box.high - box.low).norm() / 2;
}

std::optional<double> RayCaster::entry(const V& point_world, double inset_m) const {
  const V d = model_T_world_ * point_world - camera_;
  // The ray's closest approach to the bounding sphere first: most rays miss by far.
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return std::nullopt;
  const V to_centre = centre_ - camera_;
  const double along = to_centre.dot(d) / len2;
  if ((to_centre - along * d).squaredNorm() > (radius_ + inset_m) * (radius_ + inset_m)) return std::nullopt;
  // The ray enters the surface through a face turned toward the camera: the nearest such face
  // whose polygon contains the crossing. That holds for non-convex models too (the block).
  double best = std::numeric_limits<double>::infinity();
  for (const size_t f : front_faces_) {
    const auto& face = model_.faces[f];
    const double rate = face.normal.dot(d);
    if (rate >= 0.0) continue;
    const double t = (face.offset - face.normal.dot(camera_)) / rate;
    if (t <= 0.0 || t >= best) continue;
    if (contact::inside_face(model_, face, camera_ + t * d, inset_m)) best = t;
  }
  if (best == std::numeric_limits<double>::infinity()) return std::nullopt;
  return best;
}

FreeSpaceEvidence free_space_evidence(const contact::Polyhedron& model, const Eigen::Isometry3d& world_T_model,
                                      const V& camera, const std::vector<V>& object_points,
                                      const std::vector<V>& scene_points, double tolerance_m, double reach_m) {
  const RayCaster rays(model, world_T_model, camera);
  FreeSpaceEvidence e;
  // Along-ray offset of the point from the surface, in metres (positive: the point is behind).
  const auto offset = [&](const V& p, double t) { return (1.0 - t) * (p - camera).norm(); };
  std::vector<double> in_front;
  for (const V& p : object_points) {
    if (rays.beyond_bounds(p) > reach_m) {
      ++e.far;
      continue;
    }
    const auto t = rays.entry(p);
    if (!t) {
      ++e.outside;
      continue;
    }
    const double o = offset(p, *t);
    if (o > tolerance_m)
      ++(rays.entry(p, tolerance_m) ? e.seen_through : e.outside);
    else if (o < -tolerance_m)
      in_front.push_back(-o);
    else
      ++e.on_surface;
  }
  e.occluded = static_cast<int>(in_front.size());
  if (!in_front.empty()) {
    const auto mid = in_front.begin() + static_cast<std::ptrdiff_t>(in_front.size() / 2);
    std::nth_element(in_front.begin(), mid, in_front.end());
    e.occluder_depth_m = *mid;
  }
  for (const V& p : scene_points) {
    const auto t = rays.entry(p, tolerance_m);
    if (t && offset(p, *t) > tolerance_m) ++e.seen_through;
  }
  return e;
}

}  // namespace mitori::perception
