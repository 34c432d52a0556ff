#include "mitori/perception/object_tracker.hpp"

#include <cmath>

namespace mitori::perception {

ObjectTracker::ObjectTracker(contact::Polyhedron model, TrackerOptions options)
    : model_(std::move(model)), options_(std::move(options)) {}

MatchResult ObjectTracker::refine(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera,
                                  const Eigen::Isometry3d& start) const {
  const MatchResult coarse = match_surface(model_, points, start, camera, options_.match);
  MatchOptions fine = options_.match;
  fine.max_scale_m = options_.fine_max_scale_m;
  return match_surface(model_, points, coarse.world_T_model, camera, fine);
}

bool ObjectTracker::good(const MatchResult& r, size_t points) const {
  return r.inliers >= options_.min_inliers && r.fit_error_m <= options_.max_fit_error_m &&
         static_cast<double>(r.inliers) >= options_.min_inlier_fraction * static_cast<double>(points);
}

MatchResult ObjectTracker::search(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera) const {
  // Where the model's origin (the centre of its bottom face) starts. A part on the table: at
  // the centroid, on the table. A grasped part: under the lowest points of its blob, because
  // the fingers hold it from above and the lowest points are the part's own.
  std::vector<double> heights;
  heights.reserve(points.size());
  for (const auto& p : points) heights.push_back(p.z());
  std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 20), heights.end());
  const double low_z = heights[heights.size() / 20];
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int counted = 0;
  for (const auto& p : points)
    if (options_.stands_on_table || p.z() < low_z + options_.low_band_m) {
      centroid += p;
      ++counted;
    }
  centroid /= std::max(1, counted);
  // The visible surface lies toward the camera from the axis: start a little behind it.
  Eigen::Vector3d start = centroid + (centroid - camera).normalized() * 0.01;
  start.z() = options_.stands_on_table ? 0.0 : low_z;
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
        const MatchResult r = refine(points, camera, match_surface(model_, points, initial, camera, coarse).world_T_model);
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
    // Tracking: a medium stage first (a scale of a few sensor sigmas, so that points of every
    // face pull, and a part slid along its own faces comes back), then the fine one.
    MatchOptions medium = options_.match;
    medium.max_scale_m = options_.tracking_max_scale_m;
    const MatchResult r = refine(points, camera, match_surface(model_, points, *last_, camera, medium).world_T_model);
    if (good(r, points.size())) {
      if (static_cast<double>(r.inliers) >= options_.recheck_below_fraction * static_cast<double>(points.size())) {
        last_ = r.world_T_model;
        return r;
      }
      ++searches_;
      const MatchResult fresh = search(points, camera);
      const MatchResult& best = fresh.inliers > r.inliers && good(fresh, points.size()) ? fresh : r;
      last_ = best.world_T_model;
      return best;
    }
  }
  ++searches_;
  const MatchResult r = search(points, camera);
  if (!good(r, points.size())) {
    last_.reset();
    return std::nullopt;
  }
  last_ = r.world_T_model;
  return r;
}

}  // namespace mitori::perception
