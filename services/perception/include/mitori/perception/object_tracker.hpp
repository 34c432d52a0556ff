// One CAD model followed through depth frames (thesis 3.3): found globally on the first frame
// it is seen in (a search over orientations from the points' centroid, each refined by the
// weighted matcher), then tracked from its last pose, and found again when the fit fails (too
// few inliers, too large an error, rays seen through it). Poses are compared by their
// free-space evidence (free_space.hpp), not by inliers alone: with the demonstrator's fingers
// around the part, a pose that explains the fingers has inliers too, but the camera sees
// through it. The grasped part is kept out of the object it touches (separation.hpp), a lost
// part is looked for where it was lost before anywhere else, a search result that jumped
// farther than a hand moves is not the part, and of a symmetric part's alike poses the one
// numbered as before is kept. Pure: Eigen and libs/contact.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/contact/solid.hpp"
#include "mitori/perception/free_space.hpp"
#include "mitori/perception/surface_matcher.hpp"
#include "mitori/perception/worker_pool.hpp"

namespace mitori::perception {

struct TrackerOptions {
  MatchOptions match;                         // the coarse stage (from the last pose or a search start)
  double fine_max_scale_m = 0.001;            // the fine stage after it: the sensor noise, not the fingers
  double fine_occluder_margin_m = 0.002;      // and without points this far in front of the model
  double tracking_max_scale_m = 0.003;        // the first stage when tracking from the last pose
  double tracking_occluder_margin_m = 0.004;  // (the part moves a few mm between frames)
  int min_points = 60;                        // fewer points of the object: not seen in this frame
  int min_inliers = 40;
  // A pose that explains (on its surface or hidden behind an occluder) fewer of the object's
  // points than this is a wrong local minimum (half the part fitted, the rest left over),
  // however small its error: search again.
  double min_explained_fraction = 0.5;
  // A pose the camera sees through at more than this fraction of its surface points is wrong
  // (a right one: a few percent at the silhouette; the peg fitted into the withdrawing hand's
  // box, which has more points on it than the peg in the hole: 8-9 %).
  double max_seen_through_fraction = 0.05;
  // A tracked pose whose support (FreeSpaceEvidence::score) falls below this fraction of the
  // last frame's, or that is seen through at all beyond noise, is checked against a fresh
  // search, and the better supported kept: a part slid or tilted along its own faces is a local
  // minimum that tracking alone never leaves.
  double recheck_below_support = 0.85;
  double recheck_seen_through_fraction = 0.03;
  double ray_tolerance_m = 0.002;  // along a ray, this near the surface is on it (the noise is along rays)
  // The motion prior when tracking: a candidate pose's support counts this many points less
  // per millimetre it lies from the last pose.
  double support_per_mm_moved = 1.0;
  // Faster than this between frames: not a prediction, and while the part is tracked, a pose
  // a search found this far or turned this much is not the part.
  double max_motion_per_frame_m = 0.02;
  double max_turn_per_frame_rad = 0.35;
  // While the part's support has collapsed (the last pose kept had less than
  // recheck_below_support of the one before: the hand that lets go passes in front of it), a
  // pose farther from the prediction than this fraction of the model's bounding radius is not
  // taken: the hand's faces, a few millimetres off with more points on them, pull the match onto
  // the hand, while the part itself moves a small fraction of its size in a frame. The last pose
  // kept is held instead. A fraction of the model, so that a larger part may move as much more.
  double collapsed_reach_of_radius = 0.1;
  // A pose held (a search found the part only out of its reach) for this many frames in a row
  // was the wrong one to hold: the part moved on while the tracker stood still. The search's
  // answer is then taken wherever it lies.
  int max_held_frames = 5;
  // A part lost is first looked for within this of where it was last seen, then everywhere.
  double reacquire_reach_m = 0.03;
  // With the sensor's sample spacing known (set_sample_angle): points this many spacings apart
  // are one surface. Wide enough to bridge a slanted face's wider spacing and a missing return,
  // narrow enough that the hand withdrawn a few centimetres is another cluster.
  double cluster_link_samples = 4.0;
  double max_fit_error_m = 0.003;  // worse: lost, search again next frame
  // The global search: rotations about the vertical through the centroid in these steps,
  // combined with these tilts (radians) about two horizontal axes.
  double yaw_step_rad = 0.2618;   // 15 degrees
  int coarse_points = 120;        // about this many of the points in each start's coarse stage
  int coarse_iterations = 15;     // ... and its iterations (it only has to come within the fine stage's reach)
  double search_margin_m = 0.02;  // ... those within the model's bounding sphere and this of a start
  int shift_points = 400;         // about this many of the points (and a share of the scene) rank the shifts
  std::vector<double> tilts_rad = {0.0};
  bool stands_on_table = false;  // the environment object: its bottom at z = 0
  double low_band_m = 0.02;      // a grasped part's search starts under its lowest points
};

class ObjectTracker {
 public:
  ObjectTracker(contact::Polyhedron model, TrackerOptions options);

  // The object's pose from this frame's points (world), or nothing when it is not seen well.
  // `scene` holds the frame's other points (any class, the object's excluded): they only count
  // when a pose claims a surface where the camera saw past it.
  // `obstacle_pose`: where the solid given to keep_out_of() stands in this frame, if seen.
  std::optional<MatchResult> update(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera,
                                    const std::vector<Eigen::Vector3d>& scene = {},
                                    const std::optional<Eigen::Isometry3d>& obstacle_pose = std::nullopt);
  // The part cannot overlap this solid (the object it touches): every match pushes it out.
  void keep_out_of(const contact::Polyhedron& obstacle);
  // The angle between neighbouring sampled rays (the sample stride over the focal length, in
  // pixels): once known, only the clusters of points near where the part was are taken as the
  // part's (point_clusters.hpp), the rest (the hand that let go of it) as another thing.
  // 0: every point given is the part's.
  void set_sample_angle(double rad) { sample_angle_rad_ = rad; }
  // The free-space evidence of the last pose update() returned.
  const FreeSpaceEvidence& evidence() const { return evidence_; }

  bool tracking() const { return last_.has_value(); }
  void reset() {
    last_.reset();
    velocity_ = Eigen::Vector3d::Zero();
    before_score_ = 0.0;
    held_frames_ = 0;
  }
  uint64_t searches() const { return searches_; }
  // Candidates spread over these threads from now on (nothing: on the caller's alone).
  void use_workers(WorkerPool* pool) { pool_ = pool; }

 private:
  struct Candidate {
    MatchResult fit;
    FreeSpaceEvidence evidence;
  };
  // The points of the clusters within reach of where the part should be, or all of them when
  // it has not been seen yet or nothing is near there (it moved while out of sight).
  const std::vector<Eigen::Vector3d>& own_points(const std::vector<Eigen::Vector3d>& points,
                                                 const Eigen::Vector3d& camera);
  Candidate search(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera) const;
  Candidate judged(MatchResult fit, const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera) const;
  bool good(const Candidate& c) const;
  std::optional<MatchResult> keep(Candidate c);
  // While tracking: the last fit kept again, the part at rest there (collapsed_reach_of_radius).
  std::optional<MatchResult> hold();
  bool collapsed() const {
    return before_score_ > 0.0 && evidence_.score() < options_.recheck_below_support * before_score_;
  }
  // The match from `start` (with `first`, then the fine stage), judged by its free-space
  // evidence; when many points lie in front of it, also the same pose moved toward the camera by
  // their depth, the better supported kept: a pose behind the part's real surface takes that
  // surface for an occluder and stays there, which the fine stage alone cannot see.
  Candidate refine(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera,
                   const Eigen::Isometry3d& start, const MatchOptions& first) const;
  // The two halves of refine(): the match (`first`, then the fine stage) judged, and the
  // shifts along the visible faces' normals when the evidence calls for them.
  Candidate matched(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera,
                    const Eigen::Isometry3d& start, const MatchOptions& first) const;
  Candidate shifted(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera, Candidate best) const;
  MatchResult fine(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera,
                   const Eigen::Isometry3d& start) const;

  const Obstacle* obstacle() const { return obstacle_ ? &*obstacle_ : nullptr; }
  void for_each(size_t n, const std::function<void(size_t)>& fn) const {
    if (pool_ != nullptr) return pool_->for_each(n, fn);
    for (size_t i = 0; i < n; ++i) fn(i);
  }

  contact::Polyhedron model_;
  ModelFaces faces_;                           // model_'s, prepared for the matcher and the rays
  std::vector<Eigen::Isometry3d> symmetries_;  // motions of the model onto itself
  double yaw_period_rad_;                      // the search's yaw range (contact::yaw_period_rad)
  std::optional<Separation> separation_;
  std::optional<Obstacle> obstacle_;  // this frame's
  contact::Box model_box_;            // its bounding box, model coordinates
  TrackerOptions options_;
  std::optional<Eigen::Isometry3d> last_;
  std::optional<Eigen::Isometry3d> remembered_;         // the last pose kept, through losses and resets
  FreeSpaceEvidence evidence_;                          // of the last pose kept
  std::optional<MatchResult> held_;                     // the fit of the last pose kept
  double before_score_ = 0.0;                           // the support of the one kept before it (0: none)
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();  // its motion in the frame before
  std::vector<Eigen::Vector3d> scene_;                  // this frame's scene points near the object
  std::vector<Eigen::Vector3d> own_;                    // this frame's points near the part (own_points)
  double sample_angle_rad_ = 0.0;
  uint64_t searches_ = 0;
  int held_frames_ = 0;  // hold() in a row
  WorkerPool* pool_ = nullptr;
};

}  // namespace mitori::perception
