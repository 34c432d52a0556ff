#include "frame_monitor_node.hpp"

#include <cmath>
#include <cstdio>

namespace mitori::frame_monitor {

FrameMonitorConfig FrameMonitorConfig::from(runtime::ConfigMap& m) {
  FrameMonitorConfig c;
  c.topic = m.text("topic", c.topic, 64);
  c.window_s = m.number("window_s", c.window_s, 0.1, 600.0);
  c.report_period_s = m.number("report_period_s", c.report_period_s, 0.05, 600.0);
  return c;
}

FrameMonitorNode::FrameMonitorNode(const FrameMonitorConfig& config) : config_(config), meter_(config.window_s) {}

void FrameMonitorNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  reader_.emplace(ctx.participant, config_.topic);
  stats_writer_.emplace(ctx.participant, "stream_stats");
  idl::copy_bounded(stats_.service, ctx.service_name);
  idl::copy_bounded(stats_.topic, config_.topic);
  ctx.dispatcher.on_data<mitori_sensing_DepthFrame>(
      *reader_, [this](const auto& frame, const auto& info) { on_frame(frame, info); });
  ctx.dispatcher.on_status(*reader_, [this](const mesh::StatusEvent& e) {
    if (const auto* lost = std::get_if<mesh::SampleLostEvent>(&e)) dds_lost_ += static_cast<uint64_t>(lost->change);
    if (std::holds_alternative<mesh::IncompatibleQosEvent>(e) || std::holds_alternative<mesh::SampleLostEvent>(e)) {
      log_->warn("{}: {}", config_.topic, mesh::describe(e));
    } else {
      log_->info("{}: {}", config_.topic, mesh::describe(e));
    }
  });
  ctx.log.info("monitoring {}", config_.topic);
}

void FrameMonitorNode::on_frame(const mitori_sensing_DepthFrame& f, const mesh::SampleInfo& info) {
  const DepthFrameView view{f.width,         f.height,       f.intrinsics.fx, f.intrinsics.fy, f.intrinsics.cx,
                            f.intrinsics.cy, f.depth_unit_m, f.min_valid_m,   f.max_valid_m,   f.depth._length};
  const auto problem = depth_frame_problem(view);
  std::lock_guard lock(mutex_);
  if (problem) {
    // Bad input from the network is counted and logged, never trusted.
    ++rejected_;
    last_rejection_ = *problem;
    log_->warn("rejected frame seq {} from {}: {}", f.header.seq, f.camera_id, *problem);
    return;
  }
  const uint64_t bytes = static_cast<uint64_t>(f.depth._length) * sizeof(uint16_t);
  meter_.add(f.header.seq, info.source_timestamp, dds_time(), bytes);
}

std::chrono::nanoseconds FrameMonitorNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<int64_t>(config_.report_period_s * 1e9));
}

void FrameMonitorNode::tick(std::chrono::steady_clock::time_point) {
  {
    std::lock_guard lock(mutex_);
    last_figures_ = meter_.figures(dds_time());
    const auto& f = last_figures_;
    stats_.window_s = f.window_s;
    stats_.rate_hz = f.rate_hz;
    stats_.period_min_ms = f.period_min_ms;
    stats_.period_max_ms = f.period_max_ms;
    stats_.period_std_ms = f.period_std_ms;
    stats_.latency_mean_ms = f.latency_mean_ms;
    stats_.latency_max_ms = f.latency_max_ms;
    stats_.bandwidth_mbps = f.bandwidth_mbps;
    stats_.received = f.received;
    stats_.lost = f.lost;
    stats_.rejected = rejected_;
    idl::copy_bounded(stats_.last_rejection, last_rejection_);
  }
  stats_.header.stamp_ns = dds_time();
  ++stats_.header.seq;
  if (auto st = stats_writer_->write(stats_); !st) log_->warn("stats write failed: {}", st.message());
  log_->info(
      "{}: {:.1f} Hz, period {:.1f}..{:.1f} ms, latency {:.2f} ms mean, {:.1f} Mb/s, "
      "{} received, {} lost, {} rejected",
      config_.topic, stats_.rate_hz, stats_.period_min_ms, stats_.period_max_ms, stats_.latency_mean_ms,
      stats_.bandwidth_mbps, stats_.received, stats_.lost, stats_.rejected);
}

runtime::ServiceHealth FrameMonitorNode::health() const {
  std::lock_guard lock(mutex_);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s %.1f Hz, %llu received, %llu lost, %llu rejected", config_.topic.c_str(),
                last_figures_.rate_hz, static_cast<unsigned long long>(last_figures_.received),
                static_cast<unsigned long long>(last_figures_.lost), static_cast<unsigned long long>(rejected_));
  return {rejected_ > 0, buf};
}

}  // namespace mitori::frame_monitor
