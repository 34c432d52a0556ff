// The frame source service: renders the synthetic scene and publishes depth frames on the
// sensor-stream topic at a fixed rate.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mitori/frame_source/synthetic_scene.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::frame_source {

struct FrameSourceConfig {
  std::string camera_id = "camera0";
  std::string frame_id = "camera0_optical";
  double rate_hz = 15.0;  // thesis sensor: 15 fps, up to 30
  SceneConfig scene;

  static FrameSourceConfig from(runtime::ConfigMap& map);
};

class FrameSourceNode final : public runtime::Service {
 public:
  explicit FrameSourceNode(const FrameSourceConfig& config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  runtime::ServiceHealth health() const override;

 private:
  FrameSourceConfig config_;
  SyntheticScene scene_;
  std::vector<uint16_t> depth_mm_;
  mitori_sensing_DepthFrame frame_{};
  std::optional<mesh::Writer<mitori_sensing_DepthFrame>> writer_;
  spdlog::logger* log_ = nullptr;
  std::chrono::steady_clock::time_point started_;
  uint64_t written_ = 0;
  uint64_t write_failures_ = 0;
};

}  // namespace mitori::frame_source
