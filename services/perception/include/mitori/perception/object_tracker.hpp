// One CAD model followed through depth frames (thesis 3.3): found globally on the first frame
// it is seen in (a search over orientations from the points' centroid, each refined by the
// weighted matcher, the best fit kept), then tracked from its last pose, and found again when
// the fit fails (too few inliers, too large an error). Pure: Eigen and libs/contact.
#pragma once

#include <optional>
#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/perception/surface_matcher.hpp"

namespace mitori::perception {

struct TrackerOptions {
  MatchOptions match;               // the coarse stage (from the last pose or a search start)
  double fine_max_scale_m = 0.001;  // the fine stage after it: the sensor noise, not the fingers
  double tracking_max_scale_m = 0.003;  // the first stage when tracking from the last pose
  int min_points = 60;             // fewer points of the object: not seen in this frame
  int min_inliers = 40;
  // A pose that explains fewer of the object's points than this is a wrong local minimum (half
  // the part fitted, the rest left over), however small its error: search again.
  double min_inlier_fraction = 0.7;
  // A tracked pose that explains fewer than this is checked against a fresh search, and the one
  // that explains more points is kept: a part slid or tilted along its own faces is a local
  // minimum that tracking alone never leaves.
  double recheck_below_fraction = 0.9;
  double max_fit_error_m = 0.003;  // worse: lost, search again next frame
  // The global search: rotations about the vertical through the centroid in these steps,
  // combined with these tilts (radians) about two horizontal axes.
  double yaw_step_rad = 0.2618;    // 15 degrees
  std::vector<double> tilts_rad = {0.0};
  bool stands_on_table = false;    // the environment object: its bottom at z = 0
  double low_band_m = 0.02;        // a grasped part's search starts under its lowest points
};

class ObjectTracker {
 public:
  ObjectTracker(contact::Polyhedron model, TrackerOptions options);

  // The object's pose from this frame's points (world), or nothing when it is not seen well.
  std::optional<MatchResult> update(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera);

  bool tracking() const { return last_.has_value(); }
  void reset() { last_.reset(); }
  uint64_t searches() const { return searches_; }

 private:
  MatchResult search(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera) const;
  bool good(const MatchResult& r, size_t points) const;
  // The coarse match from `start`, then the fine one with the sensor-sized robust scale.
  MatchResult refine(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& camera,
                     const Eigen::Isometry3d& start) const;

  contact::Polyhedron model_;
  TrackerOptions options_;
  std::optional<Eigen::Isometry3d> last_;
  uint64_t searches_ = 0;
};

}  // namespace mitori::perception
