// The depth camera service, with one of two sources of frames (config `source`):
//  - render (simulation, the default): renders the scene the world service reports
//    (world_truth: the CAD models at their true poses, the table, the demonstrator's fingers)
//    from the configured camera pose, adds the stereo sensor's noise (DepthCameraNode);
//  - folder: plays a real sensor's recorded 16-bit depth images, one per tick, with the
//    intrinsics of its file, and does not read world_truth (FolderPlaybackNode).
// Either publishes depth frames on the sensor-stream topic at the configured rate.
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mitori/cell/calibration.hpp"
#include "mitori/depth_camera/depth_renderer.hpp"
#include "mitori/depth_camera/image_folder.hpp"
#include "mitori/depth_camera/stereo_noise.hpp"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::depth_camera {

enum class FrameSource { kRender, kFolder };

struct DepthCameraConfig {
  std::string config_file;  // where this came from, for error messages
  FrameSource source = FrameSource::kRender;
  std::string camera_id = "camera0";
  std::string world_id = "sim";  // the world_truth instance it renders; empty: any
  std::string frame_id = "camera0_optical";
  std::filesystem::path parts_dir;  // the part pair it renders (runtime::parts_dir)
  double rate_hz = 15.0;            // thesis sensor: 15 fps, up to 30
  // What it renders with: the intrinsics and pose of the calibration file its config names
  // (`calibration`, relative to the config's folder; default the shipped one), which perception
  // shares.
  cell::CameraCalibration calibration;
  StereoNoiseConfig noise;  // min_valid_m and max_valid_m also label played frames
  uint64_t seed = 1;
  // source: folder. Relative paths are relative to the working directory (as parts).
  ImageFolderConfig folder;               // the images, the metres of one count, loop
  std::filesystem::path intrinsics_file;  // empty: <folder>/intrinsics.yaml

  static DepthCameraConfig from(runtime::ConfigMap& map);
};

// The node the config's source asks for. Throws runtime::ConfigError on a setup error of the
// folder source (naming the config file, the field and the folder's or intrinsics file's problem).
std::unique_ptr<runtime::Service> make_node(DepthCameraConfig config);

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
  camera::Intrinsics intrinsics_;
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

// source: folder. Each tick plays the folder's next image; an unusable one is skipped (its tick
// publishes nothing), counted and logged. After the last image it starts again (loop) or stops
// publishing, saying so once in the log and from then on in health.
class FolderPlaybackNode final : public runtime::Service {
 public:
  explicit FolderPlaybackNode(DepthCameraConfig config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  runtime::ServiceHealth health() const override;

 private:
  void on_skipped(const FolderStep& step);
  void on_pass_completed();

  DepthCameraConfig config_;
  std::filesystem::path intrinsics_file_;
  std::optional<ImageFolder> folder_;
  std::vector<uint16_t> depth_mm_;
  mitori_sensing_DepthFrame frame_{};
  std::optional<mesh::Writer<mitori_sensing_DepthFrame>> writer_;
  spdlog::logger* log_ = nullptr;
  uint64_t written_ = 0;
  uint64_t announced_passes_ = 0;  // completed passes already logged
  std::string last_problem_;       // of the last skipped image: "name: what was wrong"
};

}  // namespace mitori::depth_camera
