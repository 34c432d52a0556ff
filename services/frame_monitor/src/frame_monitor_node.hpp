// The frame monitor service: receives depth frames, rejects and counts bad ones, and reports
// rate, loss and latency on the stream_stats topic and in its health.
#pragma once

#include <atomic>
#include <mutex>
#include <optional>
#include <string>

#include "mitori/frame_monitor/stream_meter.hpp"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::frame_monitor {

struct FrameMonitorConfig {
  std::string topic = "depth_frames";
  double window_s = 2.0;
  double report_period_s = 1.0;

  static FrameMonitorConfig from(runtime::ConfigMap& map);
};

class FrameMonitorNode final : public runtime::Service {
 public:
  explicit FrameMonitorNode(const FrameMonitorConfig& config);

  void configure(runtime::Context& ctx) override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  runtime::ServiceHealth health() const override;

 private:
  void on_frame(const mitori_sensing_DepthFrame& frame, const mesh::SampleInfo& info);

  FrameMonitorConfig config_;
  spdlog::logger* log_ = nullptr;
  std::optional<mesh::Reader<mitori_sensing_DepthFrame>> reader_;
  std::optional<mesh::Writer<mitori_system_StreamStats>> stats_writer_;
  mitori_system_StreamStats stats_{};

  mutable std::mutex mutex_;  // the meter is fed by the dispatcher, read by tick
  StreamMeter meter_;
  uint64_t rejected_ = 0;
  std::string last_rejection_;
  StreamFigures last_figures_;
  std::atomic<uint64_t> dds_lost_{0};
};

}  // namespace mitori::frame_monitor
