// The depth camera service (simulation): renders the scene the world service reports
// (world_truth: the CAD models at their true poses, the table, the demonstrator's fingers)
// from the configured camera pose, adds the stereo sensor's noise, and publishes depth frames
// on the sensor-stream topic at the configured rate.
#pragma once

#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mitori/depth_camera/cell.hpp"
#include "mitori/depth_camera/depth_renderer.hpp"
#include "mitori/depth_camera/stereo_noise.hpp"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::depth_camera {

struct DepthCameraConfig {
  std::string camera_id = "camera0";
  std::string frame_id = "camera0_optical";
  std::string models_dir;             // empty: the installed or source tree's models/
  double rate_hz = 15.0;              // thesis sensor: 15 fps, up to 30
  uint32_t width = 280;               // thesis sensor: 280 x 200, up to 640 x 480
  uint32_t height = 200;
  double horizontal_fov_rad = 0.7;
  Eigen::Vector3d eye_m = kDefaultEye;         // camera centre, world
  Eigen::Vector3d target_m = kDefaultTarget;   // what it looks at
  StereoNoiseConfig noise;
  uint64_t seed = 1;

  static DepthCameraConfig from(runtime::ConfigMap& map);
};

class DepthCameraNode final : public runtime::Service {
 public:
  explicit DepthCameraNode(DepthCameraConfig config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  runtime::ServiceHealth health() const override;

 private:
  struct Scene {
    bool known = false;
    Eigen::Isometry3d peg, block, occluder;
    Eigen::Vector3d occluder_size = Eigen::Vector3d::Zero();
    bool peg_in_view = false, block_in_view = false, occluder_in_view = false;
  };
  void on_truth(const mitori_sim_WorldTruth& truth);

  DepthCameraConfig config_;
  Intrinsics intrinsics_;
  Eigen::Isometry3d world_T_camera_;
  DepthRenderer renderer_;
  StereoNoise noise_;
  int peg_id_ = -1, block_id_ = -1, occluder_id_ = -1;
  Eigen::Vector3d occluder_built_size_ = Eigen::Vector3d::Zero();
  std::vector<float> true_m_;
  std::vector<uint16_t> depth_mm_;
  mitori_sensing_DepthFrame frame_{};
  std::optional<mesh::Reader<mitori_sim_WorldTruth>> truth_reader_;
  std::optional<mesh::Writer<mitori_sensing_DepthFrame>> writer_;
  spdlog::logger* log_ = nullptr;
  mutable std::mutex scene_mutex_;
  Scene scene_;
  uint64_t written_ = 0;
  uint64_t truth_rejected_ = 0;
};

}  // namespace mitori::depth_camera
