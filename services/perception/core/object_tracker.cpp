#include "mitori/perception/object_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "mitori/contact/solid.hpp"
#include "mitori/perception/point_clusters.hpp"

namespace mitori::perception {

ObjectTracker::ObjectTracker(contact::Polyhedron model, TrackerOptions options)
    : model_(std::move(model)),
      faces_(model_),
      symmetries_(contact::symmetries(model_)),
      yaw_period_rad_(contact::yaw_period_rad(symmetries_)),
      model_box_(contact::bounding_box(model_)),
      options_(std::move(options)) {}

MatchResult ObjectTracker::fine(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera,
                                const Eigen::Isometry3d& start) const {
  MatchOptions fine = options_.match;
  fine.max_scale_m = options_.fine_max_scale_m;
  fine.occluder_margin_m = options_.fine_occluder_margin_m;
  return match_surface(faces_, points, start, camera, fine, obstacle());
}

ObjectTracker::Candidate ObjectTracker::refine(const std::vector<Eigen::Vector3d>& points,
                                               const Eigen::Vector3d& camera, const Eigen::Isometry3d& start,
                                               const MatchOptions& first) const {
  return shifted(points, camera, matched(points, camera, start, first));
}

ObjectTracker::Candidate ObjectTracker::matched(const std::vector<Eigen::Vector3d>& points,
                                                const Eigen::Vector3d& camera, const Eigen::Isometry3d& start,
                                                const MatchOptions& first) const {
  return judged(fine(points, camera, match_surface(faces_, points, start, camera, first, obstacle()).world_T_model),
                points, camera);
}

ObjectTracker::Candidate ObjectTracker::shifted(const std::vector<Eigen::Vector3d>& points,
                                                const Eigen::Vector3d& camera, Candidate best) const {
  const auto& e = best.evidence;
  if (4 * e.occluded < e.on_surface && e.seen_through <= options_.recheck_seen_through_fraction * e.on_surface)
    return best;
  // A face that sits behind its real surface takes that surface for an occluder and stays
  // there; a face beyond the part's end is seen through but its points barely pull (the fine
  // stage's reach is the sensor's noise). Both are a few millimetres along the normal of a
  // face turned toward the camera: try the pose moved along each such normal, both ways, in
  // steps (free-space evidence is cheap next to a match), and refine the best supported.
  // The shifts are ranked on an even subsample of the points and of the scene (their counts
  // only compare the shifts with each other); the best is refined and judged on all of them.
  const size_t every = std::max<size_t>(1, points.size() / static_cast<size_t>(std::max(1, options_.shift_points)));
  std::vector<Eigen::Vector3d> some_points, some_scene;
  some_points.reserve(points.size() / every + 1);
  some_scene.reserve(scene_.size() / every + 1);
  for (size_t i = 0; i < points.size(); i += every) some_points.push_back(points[i]);
  for (size_t i = 0; i < scene_.size(); i += every) some_scene.push_back(scene_[i]);
  const Eigen::Isometry3d& pose = best.fit.world_T_model;
  const Eigen::Vector3d camera_in_model = pose.inverse() * camera;
  std::vector<Eigen::Isometry3d> moves;
  for (const auto& face : model_.faces) {
    if (face.normal.dot(camera_in_model) <= face.offset) continue;
    for (const double step : {-0.009, -0.006, -0.0045, -0.003, -0.0015, 0.0015, 0.003, 0.0045, 0.006, 0.009, 0.012}) {
      Eigen::Isometry3d moved = pose;
      moved.translation() += pose.linear() * face.normal * step;
      moves.push_back(moved);
    }
  }
  std::vector<double> scores(moves.size());
  for_each(moves.size(), [&](size_t i) {
    scores[i] =
        free_space_evidence(faces_, moves[i], camera, some_points, some_scene, options_.ray_tolerance_m).score();
  });
  Eigen::Isometry3d forward = pose;
  double forward_score = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < moves.size(); ++i)
    if (scores[i] > forward_score) {
      forward_score = scores[i];
      forward = moves[i];
    }
  Candidate other = judged(fine(points, camera, forward), points, camera);
  return other.evidence.score() > best.evidence.score() ? other : best;
}

void ObjectTracker::keep_out_of(const contact::Polyhedron& obstacle) { separation_.emplace(model_, obstacle); }

ObjectTracker::Candidate ObjectTracker::judged(MatchResult fit, const std::vector<Eigen::Vector3d>& points,
                                               const Eigen::Vector3d& camera) const {
  const auto evidence =
      free_space_evidence(faces_, fit.world_T_model, camera, points, scene_, options_.ray_tolerance_m);
  return {fit, evidence};
}

bool ObjectTracker::good(const Candidate& c) const {
  const auto& e = c.evidence;
  return c.fit.inliers >= options_.min_inliers && e.on_surface >= options_.min_inliers &&
         c.fit.fit_error_m <= options_.max_fit_error_m &&
         e.seen_through <= options_.max_seen_through_fraction * e.on_surface &&
         e.on_surface + e.occluded >= options_.min_explained_fraction * static_cast<double>(e.near());
}

ObjectTracker::Candidate ObjectTracker::search(const std::vector<Eigen::Vector3d>& points,
                                               const Eigen::Vector3d& camera) const {
  // Where the model starts. A part on the table: at the centroid, its bottom on the table. A
  // grasped part, roughly upright: its bottom at the blob's lowest points (the fingers hold it
  // higher up), and also its top at the highest (its lower end may be hidden in the hole). The
  // 5 % quantiles, so that a few stray points do not decide.
  std::vector<double> heights;
  heights.reserve(points.size());
  for (const auto& p : points) heights.push_back(p.z());
  const auto quantile = [&](size_t i) {
    std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(i), heights.end());
    return heights[i];
  };
  const double low_z = quantile(heights.size() / 20);
  const double high_z = quantile(heights.size() - 1 - heights.size() / 20);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int counted = 0;
  for (const auto& p : points)
    if (options_.stands_on_table || p.z() < low_z + options_.low_band_m) {
      centroid += p;
      ++counted;
    }
  centroid /= std::max(1, counted);
  const double model_bottom = model_box_.low.z(), model_top = model_box_.high.z();
  std::vector<double> start_heights;
  if (options_.stands_on_table)
    start_heights = {-model_bottom};
  else
    start_heights = {low_z - model_bottom, high_z - model_top};
  // The coarse stage from each start only has to come within the fine stage's reach: a few
  // hundred of the points do that as well as all of them, at a fraction of the cost.
  std::vector<Eigen::Vector3d> sparse;
  const size_t every = std::max<size_t>(1, points.size() / static_cast<size_t>(std::max(1, options_.coarse_points)));
  for (size_t i = 0; i < points.size(); i += every) sparse.push_back(points[i]);
  const Eigen::Vector3d model_centre = (model_box_.low + model_box_.high) / 2;
  const double reach = (model_box_.high - model_box_.low).norm() / 2 + options_.search_margin_m;
  MatchOptions coarse = options_.match;
  coarse.max_distance_m = std::max(coarse.max_distance_m, 0.05);  // the start may be off by centimetres
  coarse.max_iterations = options_.coarse_iterations;
  MatchOptions closer = options_.match;
  closer.max_iterations = options_.coarse_iterations;
  std::vector<Eigen::Isometry3d> starts;
  for (const double start_z : start_heights)
    for (double yaw = 0.0; yaw < yaw_period_rad_ - 1e-9; yaw += options_.yaw_step_rad)  // turns alike are one
      for (const double tilt_x : options_.tilts_rad)
        for (const double tilt_y : options_.tilts_rad) {
          // The visible surface lies toward the camera from the axis: start a little behind it.
          Eigen::Vector3d start = centroid + (centroid - camera).normalized() * 0.01;
          start.z() = start_z;
          Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
          initial.linear() =
              (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()) *
               Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY()))
                  .toRotationMatrix();
          initial.translation() = start;
          starts.push_back(initial);
        }
  // Each start matched on the sparse points it could cover (the blob may hold the part and, a
  // hand's width away, the hand that let go of it) and judged on all, the starts side by side;
  // the best start alone is then refined on all of them (below), shifts along the normals included.
  std::vector<std::optional<Candidate>> matched_starts(starts.size());
  for_each(starts.size(), [&](size_t i) {
    const Eigen::Vector3d centre = starts[i] * model_centre;
    std::vector<Eigen::Vector3d> within;
    for (const auto& p : sparse)
      if ((p - centre).squaredNorm() <= reach * reach) within.push_back(p);
    if (within.size() < 6) return;
    const auto rough = match_surface(faces_, within, starts[i], camera, coarse);
    matched_starts[i] =
        judged(match_surface(faces_, within, rough.world_T_model, camera, closer, obstacle()), points, camera);
  });
  std::optional<Candidate> best;
  for (auto& matched_start : matched_starts) {
    if (!matched_start) continue;
    Candidate& c = *matched_start;
    // A pose that passes the checks beats one that does not, however many points that has.
    // Of the rest, one with the part's surface under it beats one that explains no point:
    // a start that drifted off the blob has every point far, so its support is nought,
    // and would otherwise beat the right pose of a part narrower than the hand around it,
    // whose support the fingers' points beside it ('outside') make negative.
    const auto on_part = [&](const Candidate& x) { return x.evidence.on_surface >= options_.min_inliers; };
    const bool better = !best || good(c) > good(*best) || (good(c) == good(*best) && on_part(c) > on_part(*best)) ||
                        (good(c) == good(*best) && on_part(c) == on_part(*best) &&
                         (c.evidence.score() > best->evidence.score() ||
                          (c.evidence.score() == best->evidence.score() && c.fit.fit_error_m < best->fit.fit_error_m)));
    if (better) best = std::move(c);
  }
  if (!best) return {};  // no start had points around it: nothing found (good() is false)
  Candidate refined = refine(points, camera, best->fit.world_T_model, options_.match);
  return good(refined) >= good(*best) ? refined : *best;
}

std::optional<MatchResult> ObjectTracker::keep(Candidate c) {
  // A symmetric part looks the same in several poses; a search may land on any. Keep the one
  // that numbers its features as before, so that a contact relation does not change its
  // elements when the part is found again.
  if (remembered_) c.fit.world_T_model = contact::nearest_alike(c.fit.world_T_model, symmetries_, *remembered_);
  remembered_ = c.fit.world_T_model;
  // The motion since the last frame, for the next prediction: none after a search (the last
  // pose may have been a different answer), and never more than a hand moves in a frame.
  velocity_ = Eigen::Vector3d::Zero();
  if (last_) {
    velocity_ = c.fit.world_T_model.translation() - last_->translation();
    if (velocity_.norm() > options_.max_motion_per_frame_m) velocity_ = Eigen::Vector3d::Zero();
  }
  before_score_ = last_ ? evidence_.score() : 0.0;
  held_frames_ = 0;
  last_ = c.fit.world_T_model;
  evidence_ = c.evidence;
  held_ = c.fit;
  return c.fit;
}

std::optional<MatchResult> ObjectTracker::hold() {
  ++held_frames_;
  velocity_ = Eigen::Vector3d::Zero();
  return held_;
}

const std::vector<Eigen::Vector3d>& ObjectTracker::own_points(const std::vector<Eigen::Vector3d>& points,
                                                              const Eigen::Vector3d& camera) {
  if (sample_angle_rad_ <= 0.0 || !(last_ || remembered_)) return points;
  Eigen::Isometry3d expected = last_ ? *last_ : *remembered_;
  if (last_) expected.translation() += velocity_;
  const Eigen::Vector3d centre = expected * faces_.centre();
  // The sample spacing where the part is: the rays' angle times its distance.
  const double link_m = options_.cluster_link_samples * sample_angle_rad_ * (centre - camera).norm();
  clusters_near(points, link_m, centre, faces_.radius() + options_.reacquire_reach_m, own_);
  return own_.empty() ? points : own_;
}

std::optional<MatchResult> ObjectTracker::update(const std::vector<Eigen::Vector3d>& all_points,
                                                 const Eigen::Vector3d& camera,
                                                 const std::vector<Eigen::Vector3d>& scene,
                                                 const std::optional<Eigen::Isometry3d>& obstacle_pose) {
  obstacle_.reset();
  if (separation_ && obstacle_pose) obstacle_ = Obstacle{&*separation_, *obstacle_pose};
  const std::vector<Eigen::Vector3d>& points = own_points(all_points, camera);
  if (static_cast<int>(points.size()) < options_.min_points) {
    reset();
    return std::nullopt;
  }
  // Only scene points whose rays pass near the object's own points can be seen through a pose
  // that explains them: rays within the model's size of their bounding sphere. (The points
  // themselves may lie far behind, on the table.)
  Eigen::Vector3d low = points.front(), high = low;
  for (const auto& p : points) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const Eigen::Vector3d centre = (low + high) / 2;
  const double radius = (high - low).norm() / 2 + (model_box_.high - model_box_.low).norm();
  const Eigen::Vector3d to_centre = centre - camera;
  scene_.clear();
  for (const auto& p : scene) {
    const Eigen::Vector3d ray = (p - camera).normalized();
    if ((to_centre - to_centre.dot(ray) * ray).squaredNorm() <= radius * radius) scene_.push_back(p);
  }

  if (last_) {
    // Tracking. Where the part should be: the last pose moved on by the last frame's motion
    // (a hand moves smoothly). A motion prior judges every candidate against that prediction:
    // a pose that jumped must be supported by more points than it moved millimetres, because
    // the fingers' faces offer poses a few millimetres off with as many points on them.
    Eigen::Isometry3d predicted = *last_;
    predicted.translation() += velocity_;
    const auto prior = [&](const Candidate& c) {
      return c.evidence.score() -
             options_.support_per_mm_moved * 1e3 * (c.fit.world_T_model.translation() - predicted.translation()).norm();
    };
    const double reach_m = options_.collapsed_reach_of_radius * faces_.radius();
    const auto within = [&](const Candidate& c) {
      return !collapsed() || (c.fit.world_T_model.translation() - predicted.translation()).norm() <= reach_m;
    };
    const auto steady = [&](const Candidate& c) {
      return good(c) && within(c) && c.evidence.score() >= options_.recheck_below_support * evidence_.score() &&
             c.evidence.seen_through <= options_.recheck_seen_through_fraction * c.evidence.on_surface;
    };
    // The fine stage from the prediction alone, when it holds up: one match per frame.
    Candidate tracked = judged(fine(points, camera, predicted), points, camera);
    if (steady(tracked)) return keep(tracked);
    // Otherwise also a medium stage first (a scale of a few sensor sigmas, so that points of
    // every face pull and a part that moved more than the fine stage reaches comes back), and
    // the fine stage from the last pose (the part stopped).
    MatchOptions medium = options_.match;
    medium.max_scale_m = options_.tracking_max_scale_m;
    medium.occluder_margin_m = options_.tracking_occluder_margin_m;
    std::array<Candidate, 2> fallbacks;
    for_each(2, [&](size_t i) {
      fallbacks[i] =
          i == 0 ? refine(points, camera, predicted, medium) : judged(fine(points, camera, *last_), points, camera);
    });
    for (Candidate& c : fallbacks)
      if (good(c) && within(c) && (!good(tracked) || !within(tracked) || prior(c) > prior(tracked)))
        tracked = std::move(c);
    if (steady(tracked)) return keep(tracked);
    // A search finds the best supported pose anywhere in the blob. While the part is still
    // tracked, one farther than a hand moves or turns in a frame is something else of the
    // part's size (the hand's own box, with more points on it than the part it holds).
    // (Measured from the alike pose nearest the last: a search may land on another of them.)
    const auto reachable = [&](const Candidate& c) {
      const Eigen::Isometry3d alike = contact::nearest_alike(c.fit.world_T_model, symmetries_, *last_);
      const double turn = Eigen::AngleAxisd(Eigen::Matrix3d(last_->linear().transpose() * alike.linear())).angle();
      return (alike.translation() - predicted.translation()).norm() <= options_.max_motion_per_frame_m &&
             std::abs(turn) <= options_.max_turn_per_frame_rad;
    };
    ++searches_;
    const Candidate fresh = search(points, camera);
    const bool tracked_ok = good(tracked) && within(tracked);
    const bool held_too_long = held_frames_ >= options_.max_held_frames;
    if (good(fresh) && (within(fresh) || held_too_long) &&
        (!tracked_ok || ((reachable(fresh) || held_too_long) && prior(fresh) > prior(tracked))))
      return keep(fresh);
    if (tracked_ok) return keep(tracked);
    // Something of the part's size is seen, but only out of the part's reach: hold.
    if (good(tracked) || good(fresh)) return hold();
    last_.reset();
    return std::nullopt;
  }
  ++searches_;
  if (remembered_) {
    // A part lost for a moment (the hand that let go passed in front of it) is looked for
    // where it was lost before anywhere in the blob: the hand itself, withdrawn, is a box of
    // the part's size with more points on it.
    MatchOptions coarse = options_.match;
    coarse.max_distance_m = std::max(coarse.max_distance_m, options_.reacquire_reach_m);
    const Candidate near = refine(points, camera, *remembered_, coarse);
    if (good(near)) return keep(near);
  }
  const Candidate found = search(points, camera);
  if (!good(found)) return std::nullopt;
  return keep(found);
}

}  // namespace mitori::perception
