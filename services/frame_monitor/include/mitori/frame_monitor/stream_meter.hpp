// Measures one stream as a receiver sees it: rate, period spread, latency, bandwidth over a
// sliding window, and loss from gaps in the writer's sequence numbers. Pure: times are given.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

namespace mitori::frame_monitor {

struct StreamFigures {
  double window_s = 0;
  double rate_hz = 0;
  double period_min_ms = 0;
  double period_max_ms = 0;
  double period_std_ms = 0;
  double latency_mean_ms = 0;
  double latency_max_ms = 0;
  double bandwidth_mbps = 0;
  uint64_t received = 0;
  uint64_t lost = 0;
};

class StreamMeter {
 public:
  explicit StreamMeter(double window_s) : window_ns_(static_cast<int64_t>(window_s * 1e9)) {}

  // One valid sample: its sequence number, the writer's stamp, our receive time, its size.
  void add(uint64_t seq, int64_t source_ns, int64_t receive_ns, uint64_t bytes);

  // The figures of the window ending at `now_ns`.
  StreamFigures figures(int64_t now_ns);

 private:
  struct Arrival {
    int64_t receive_ns;
    int64_t latency_ns;
    uint64_t bytes;
  };
  void expire(int64_t now_ns);

  int64_t window_ns_;
  std::deque<Arrival> window_;
  std::optional<uint64_t> last_seq_;
  uint64_t received_ = 0;
  uint64_t lost_ = 0;
};

// The parts of a depth frame that validation looks at, so it can be checked without DDS.
struct DepthFrameView {
  uint32_t width = 0;
  uint32_t height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double depth_unit_m = 0;
  double min_valid_m = 0;
  double max_valid_m = 0;
  uint64_t depth_values = 0;
};

// Why a frame from the network cannot be used, or nothing when it can.
std::optional<std::string> depth_frame_problem(const DepthFrameView& f);

}  // namespace mitori::frame_monitor
