#include "mitori/frame_monitor/stream_meter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mitori::frame_monitor {

void StreamMeter::add(uint64_t seq, int64_t source_ns, int64_t receive_ns, uint64_t bytes) {
  // A sequence number below the last is a restarted writer, not loss.
  if (last_seq_ && seq > *last_seq_ + 1) lost_ += seq - *last_seq_ - 1;
  last_seq_ = seq;
  ++received_;
  window_.push_back({receive_ns, receive_ns - source_ns, bytes});
  expire(receive_ns);
}

void StreamMeter::expire(int64_t now_ns) {
  while (!window_.empty() && window_.front().receive_ns < now_ns - window_ns_) window_.pop_front();
}

StreamFigures StreamMeter::figures(int64_t now_ns) {
  expire(now_ns);
  StreamFigures f;
  f.window_s = static_cast<double>(window_ns_) / 1e9;
  f.received = received_;
  f.lost = lost_;
  if (window_.empty()) return f;
  double latency_sum = 0;
  double latency_max = 0;
  uint64_t bytes = 0;
  for (const auto& a : window_) {
    const double ms = static_cast<double>(a.latency_ns) / 1e6;
    latency_sum += ms;
    latency_max = std::max(latency_max, ms);
    bytes += a.bytes;
  }
  const double n = static_cast<double>(window_.size());
  f.latency_mean_ms = latency_sum / n;
  f.latency_max_ms = latency_max;
  if (window_.size() >= 2) {
    // Rate from the spacing of the arrivals in the window, not from count / window, so a
    // stream that started mid-window is not under-read.
    const double span_s = static_cast<double>(window_.back().receive_ns - window_.front().receive_ns) / 1e9;
    f.rate_hz = span_s > 0 ? (n - 1) / span_s : 0;
    // The first arrival opens the span; its bytes came before it.
    const double span_bytes = static_cast<double>(bytes - window_.front().bytes);
    f.bandwidth_mbps = span_s > 0 ? span_bytes * 8.0 / span_s / 1e6 : 0;
    double sum = 0;
    double sum_sq = 0;
    double pmin = std::numeric_limits<double>::max();
    double pmax = 0;
    for (size_t i = 1; i < window_.size(); ++i) {
      const double p = static_cast<double>(window_[i].receive_ns - window_[i - 1].receive_ns) / 1e6;
      sum += p;
      sum_sq += p * p;
      pmin = std::min(pmin, p);
      pmax = std::max(pmax, p);
    }
    const double m = n - 1;
    f.period_min_ms = pmin;
    f.period_max_ms = pmax;
    f.period_std_ms = std::sqrt(std::max(0.0, sum_sq / m - (sum / m) * (sum / m)));
  }
  return f;
}

std::optional<std::string> depth_frame_problem(const DepthFrameView& f) {
  if (f.width == 0 || f.height == 0) return "zero width or height";
  const uint64_t expected = static_cast<uint64_t>(f.width) * f.height;
  if (f.depth_values != expected)
    return "holds " + std::to_string(f.depth_values) + " depth values, " + std::to_string(f.width) + "x" +
           std::to_string(f.height) + " needs " + std::to_string(expected);
  for (double k : {f.fx, f.fy, f.cx, f.cy}) {
    if (!std::isfinite(k)) return "non-finite intrinsics";
  }
  if (f.fx <= 0 || f.fy <= 0) return "focal length not positive";
  if (!std::isfinite(f.depth_unit_m) || f.depth_unit_m <= 0) return "depth unit not positive";
  if (!std::isfinite(f.min_valid_m) || !std::isfinite(f.max_valid_m) || f.min_valid_m < 0 ||
      f.min_valid_m >= f.max_valid_m)
    return "valid range is not 0 <= min < max";
  return std::nullopt;
}

}  // namespace mitori::frame_monitor
