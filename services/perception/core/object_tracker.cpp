#include "mitori/perception/object_tracker.hpp"

#include <cmath>

namespace mitori::perception {

ObjectTracker::ObjectTracker(contact::Polyhedron model, TrackerOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  double lo = 1e9, hi = -1e9;
  for (const auto& v : model_.vertices) {
    lo = std::min(lo, v.z());
    hi = std::max(hi, v.z());
  }
  model_centre_height_m_ = (lo + hi) / 2;
}

bool ObjectTracker::good(const MatchResult& r) const {
  return r.inliers >= options_.min_inliers && r.fit_error_m <= options_.max_fit_error_m;
}

MatchResult ObjectTracker::search(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera) const {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  // The visible surface lies toward the camera from the centre: start from the centroid
  // pushed away from the camera a little, at the model's mid-height.
  Eigen::Vector3d start = centroid + (centroid - camera).normalized() * 0.01;
  start.z() -= model_centre_height_m_;
  if (options_.stands_on_table) start.z() = 0.0;
  MatchResult best;
  best.fit_error_m = 1e9;
  for (double yaw = 0.0; yaw < M_PI / 2 - 1e-9; yaw += options_.yaw_step_rad)  // the models' 90-degree symmetry
    for (const double tilt_x : options_.tilts_rad)
      for (const double tilt_y : options_.tilts_rad) {
        Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
        initial.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY()))
                               .toRotationMatrix();
        initial.translation() = start;
        MatchOptions coarse = options_.match;
        coarse.max_distance_m = std::max(coarse.max_distance_m, 0.05);  // the start may be off by centimetres
        MatchResult r = match_surface(model_, points, initial, camera, coarse);
        r = match_surface(model_, points, r.world_T_model, camera, options_.match);
        const bool better = r.inliers > best.inliers * 11 / 10 ||
                            (r.inliers * 11 / 10 >= best.inliers && r.fit_error_m < best.fit_error_m);
        if (better) best = r;
      }
  return best;
}

std::optional<MatchResult> ObjectTracker::update(const std::vector<Eigen::Vector3d>& points,
                                                 const Eigen::Vector3d& camera) {
  if (static_cast<int>(points.size()) < options_.min_points) {
    last_.reset();
    return std::nullopt;
  }
  if (last_) {
    const MatchResult r = match_surface(model_, points, *last_, camera, options_.match);
    if (good(r)) {
      last_ = r.world_T_model;
      return r;
    }
  }
  ++searches_;
  const MatchResult r = search(points, camera);
  if (!good(r)) {
    last_.reset();
    return std::nullopt;
  }
  last_ = r.world_T_model;
  return r;
}

}  // namespace mitori::perception
