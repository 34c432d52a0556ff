// The perception service (thesis 3.1-3.3): from each depth frame, the pixels of the parts
// (background subtraction of the empty scene), split into the grasped and the environment
// object by each pixel's depth history, back-projected into the world, and each object's pose
// by weighted template matching of its CAD model, found globally once and then tracked.
// Publishes both objects' poses, with fit error and inliers, on object_poses for every frame.
//
// Config (YAML, every key optional):
//   camera_id: camera0            frames of other cameras are ignored
//   parts: square_peg             the part pair: a pair of models/ or a folder (runtime::parts_dir)
//   grasped_object: peg           object_id of the grasped part (its model: <parts>/peg.off)
//   environment_object: holed_block  ... of the environment part (<parts>/block.off)
//   calibration: calibration.yaml the camera's calibration file, shared with the depth camera
//                                 (relative to this config's folder; default: the shipped
//                                 deploy/config/calibration.yaml); its pose places the frames'
//                                 points in the world (their pixels come with their intrinsics)
//   background_frames: 10         frames of the empty table learnt as background
//   background_file: PATH         (default: none) where the learnt background is kept, so a restarted
//                                 perception (the empty table long gone) can go on
//   point_stride: 0               every n-th pixel in u and v becomes a point (0: ~140 columns)
// A model file that does not load is not fatal: the service keeps running, says why in its log
// and health, counts the frames it cannot use, and tries the file again every few seconds (a
// lab fixes the file without restarting the mesh).
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/perception/frame_perception.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/rejection_log.hpp"
#include "mitori/runtime/retried_setup.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::perception {

struct PerceptionConfig {
  std::string camera_id = "camera0";
  std::string grasped_object = "peg";
  std::string environment_object = "holed_block";
  std::filesystem::path parts_dir;
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();  // from the calibration file
  std::string background_file;
  PerceptionOptions options;

  static PerceptionConfig from(runtime::ConfigMap& map);
};

class PerceptionNode final : public runtime::Service {
 public:
  explicit PerceptionNode(PerceptionConfig config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  runtime::ServiceHealth health() const override;

 private:
  // All below run with mutex_ held.
  void on_frame(const mitori_sensing_DepthFrame& frame);
  bool ensure_models();  // false while a model file does not load
  void save_background() const;
  bool load_background();
  std::optional<std::string> frame_problem(const mitori_sensing_DepthFrame& frame) const;
  void publish(const mitori_sensing_DepthFrame& frame, const std::string& object, mitori_perception_ObjectRole role,
               const MatchResult& fit);
  void reject(uint64_t seq, const std::string& why);

  PerceptionConfig config_;
  Eigen::Isometry3d world_T_camera_;
  std::optional<FramePerception> perception_;  // empty while a model file does not load
  runtime::RetriedSetup model_setup_{"perception", "frames are rejected"};
  std::optional<mesh::Reader<mitori_sensing_DepthFrame>> reader_;
  std::optional<mesh::Writer<mitori_perception_ObjectPose>> writer_;
  spdlog::logger* log_ = nullptr;
  mutable std::mutex mutex_;  // frames arrive on the dispatcher, tick and health run on the runner
  uint64_t frames_ = 0, grasped_poses_ = 0, environment_poses_ = 0;
  runtime::RejectionLog rejections_;  // the first of each kind logged at once, then one per period
  double last_ms_ = 0;
};

}  // namespace mitori::perception
