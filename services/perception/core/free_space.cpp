#include "mitori/perception/free_space.hpp"

#include <algorithm>
#include <limits>

#include "mitori/contact/solid.hpp"

namespace mitori::perception {

using V = Eigen::Vector3d;

RayCaster::RayCaster(const ModelFaces& model, const Eigen::Isometry3d& world_T_model, const V& camera)
    : model_(model),
      model_T_world_(world_T_model.inverse()),
      camera_(model_T_world_ * camera),
      centre_(model.centre()),
      to_centre_(centre_ - camera_),
      radius_(model.radius()) {
  front_faces_.reserve(model.size());
  for (size_t f = 0; f < model.size(); ++f) {
    const auto& face = model.face(f);
    if (face.normal.dot(camera_) > face.offset) front_faces_.push_back({f, face.offset - face.normal.dot(camera_)});
  }
}

std::optional<double> RayCaster::entry(const V& point_world, double inset_m) const {
  const V d = model_T_world_ * point_world - camera_;
  // The ray's closest approach to the bounding sphere first: most rays miss by far.
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return std::nullopt;
  const double along = to_centre_.dot(d) / len2;
  if ((to_centre_ - along * d).squaredNorm() > (radius_ + inset_m) * (radius_ + inset_m)) return std::nullopt;
  // The ray enters the surface through a face turned toward the camera: the nearest such face
  // whose polygon contains the crossing. That holds for non-convex models too (the block).
  double best = std::numeric_limits<double>::infinity();
  for (const auto& front : front_faces_) {
    const double rate = model_.face(front.face).normal.dot(d);
    if (rate >= 0.0) continue;
    const double t = front.height / rate;
    if (t <= 0.0 || t >= best) continue;
    if (model_.inside(front.face, camera_ + t * d, inset_m)) best = t;
  }
  if (best == std::numeric_limits<double>::infinity()) return std::nullopt;
  return best;
}

FreeSpaceEvidence free_space_evidence(const ModelFaces& model, const Eigen::Isometry3d& world_T_model, const V& camera,
                                      const std::vector<V>& object_points, const std::vector<V>& scene_points,
                                      double tolerance_m, double reach_m) {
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
