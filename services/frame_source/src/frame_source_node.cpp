#include "frame_source_node.hpp"

#include <cmath>

namespace mitori::frame_source {

FrameSourceConfig FrameSourceConfig::from(runtime::ConfigMap& m) {
  FrameSourceConfig c;
  c.camera_id = m.text("camera_id", c.camera_id, 32);
  c.frame_id = m.text("frame_id", c.frame_id, 32);
  c.rate_hz = m.number("rate_hz", c.rate_hz, 0.1, 1000.0);
  c.scene.width = static_cast<uint32_t>(m.integer("width", c.scene.width, 1, 1280));
  c.scene.height = static_cast<uint32_t>(m.integer("height", c.scene.height, 1, 960));
  c.scene.horizontal_fov_rad = m.number("horizontal_fov_rad", c.scene.horizontal_fov_rad, 0.1, 3.0);
  c.scene.min_valid_m = m.number("min_valid_m", c.scene.min_valid_m, 0.01, 100.0);
  c.scene.max_valid_m = m.number("max_valid_m", c.scene.max_valid_m, 0.01, 100.0);
  if (c.scene.min_valid_m >= c.scene.max_valid_m)
    throw runtime::ConfigError(m.source() + ": min_valid_m must be below max_valid_m");
  return c;
}

FrameSourceNode::FrameSourceNode(const FrameSourceConfig& config)
    : config_(config), scene_(config.scene), depth_mm_(scene_.pixel_count()) {
  idl::copy_bounded(frame_.camera_id, config_.camera_id);
  idl::copy_bounded(frame_.header.frame_id, config_.frame_id);
  frame_.width = config_.scene.width;
  frame_.height = config_.scene.height;
  const auto& k = scene_.intrinsics();
  frame_.intrinsics = {k.fx, k.fy, k.cx, k.cy};
  frame_.depth_unit_m = 0.001f;
  frame_.min_valid_m = static_cast<float>(config_.scene.min_valid_m);
  frame_.max_valid_m = static_cast<float>(config_.scene.max_valid_m);
  idl::borrow_sequence(frame_.depth, std::span<uint16_t>(depth_mm_));
}

void FrameSourceNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  writer_.emplace(ctx.participant, "depth_frames");
  started_ = std::chrono::steady_clock::now();
  ctx.log.info("publishing {}x{} depth frames at {} Hz on depth_frames", frame_.width, frame_.height, config_.rate_hz);
}

std::chrono::nanoseconds FrameSourceNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(1e9 / config_.rate_hz)));
}

void FrameSourceNode::tick(std::chrono::steady_clock::time_point now) {
  const double t_s = std::chrono::duration<double>(now - started_).count();
  scene_.render(t_s, depth_mm_);
  frame_.header.stamp_ns = dds_time();
  ++frame_.header.seq;
  if (auto st = writer_->write(frame_); !st) {
    // A best-effort write fails only when the writer itself is broken; count, keep going.
    if (write_failures_++ == 0) log_->warn("depth frame write failed: {}", st.message());
    return;
  }
  ++written_;
}

runtime::ServiceHealth FrameSourceNode::health() const {
  return {write_failures_ > 0, std::to_string(written_) + " frames written, " + std::to_string(write_failures_) +
                                   " failed, " + std::to_string(writer_ ? writer_->matched_readers() : 0) + " readers"};
}

}  // namespace mitori::frame_source
