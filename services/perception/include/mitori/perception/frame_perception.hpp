// One depth frame to the objects' poses, as the perception service does it, without DDS: the
// empty scene learnt from the first frames, each pixel classified (segmentation.hpp), every
// n-th pixel turned into a point of the world, and each object's tracker updated with its
// points, the rest of the scene counting as free-space evidence (free_space.hpp). The service,
// the benchmark and the scoring against truth all run this one path.
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/camera/pinhole.hpp"
#include "mitori/perception/object_tracker.hpp"
#include "mitori/perception/segmentation.hpp"
#include "mitori/perception/worker_pool.hpp"

namespace mitori::perception {

// A grasped part: held roughly upright by a hand, which may hide any part of it.
TrackerOptions grasped_tracker_options();
// The environment object: it stands on the table.
TrackerOptions environment_tracker_options();

struct PerceptionOptions {
  SegmentationConfig segmentation;
  int background_frames = 10;    // the first frames, of the empty scene
  int point_stride = 0;          // every n-th pixel in u and v; 0: point_stride_for(width)
  int grasped_point_stride = 0;  // ... of the grasped part; 0: grasped_point_stride_for(width)
  TrackerOptions grasped = grasped_tracker_options();
  TrackerOptions environment = environment_tracker_options();
  // Threads a frame that has to search spreads its candidates over (the same answer with any
  // number): 0 one per core the process may run on, at most four; 1 none but the caller's.
  unsigned threads = 0;
};

struct Sighting {
  MatchResult fit;
  FreeSpaceEvidence evidence;
};

struct FrameOutcome {
  bool restarted = false;            // a new image size: a new segmenter, trackers reset
  bool background_frame = false;     // the frame went into the empty scene
  bool background_finished = false;  // ... and completed it
  SegmentationCounts counts;
  std::optional<Sighting> grasped, environment;
};

class FramePerception {
 public:
  FramePerception(contact::Polyhedron grasped, contact::Polyhedron environment, const Eigen::Isometry3d& world_T_camera,
                  PerceptionOptions options = {});

  // `depth`: row-major, k.width x k.height values in units of depth_unit_m, 0 = no return. The
  // caller has checked the size and the intrinsics.
  FrameOutcome process(std::span<const uint16_t> depth, const camera::Intrinsics& k, double depth_unit_m);

  // After a restart, to put back a background kept from an earlier run.
  Segmenter* segmenter() { return segmenter_.get(); }
  const Segmenter* segmenter() const { return segmenter_.get(); }
  // This frame's classes (row-major), for scoring the segmentation.
  const std::vector<PixelClass>& classes() const { return classes_; }
  const Eigen::Isometry3d& world_T_camera() const { return world_T_camera_; }
  // This frame's points (world) of the grasped part, of the environment object and of the
  // rest of the scene, as the trackers were given them: for a baseline matcher on the same data.
  const std::vector<Eigen::Vector3d>& grasped_points() const { return grasped_points_; }
  const std::vector<Eigen::Vector3d>& environment_points() const { return environment_points_; }
  const std::vector<Eigen::Vector3d>& other_points() const { return other_points_; }

 private:
  int grasped_point_stride(int width) const {
    return options_.grasped_point_stride > 0 ? options_.grasped_point_stride : grasped_point_stride_for(width);
  }

  contact::Polyhedron grasped_model_, environment_model_;
  Eigen::Isometry3d world_T_camera_;
  PerceptionOptions options_;
  std::unique_ptr<WorkerPool> workers_;  // before the trackers, which point at it
  ObjectTracker grasped_, environment_;
  std::unique_ptr<Segmenter> segmenter_;
  std::vector<PixelClass> classes_;
  std::vector<Eigen::Vector3d> grasped_points_, environment_points_, other_points_, scene_points_;
  int background_seen_ = 0;
};

}  // namespace mitori::perception
