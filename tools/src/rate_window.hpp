// The statistics of `mitori hz` and `mitori bw` over the last N samples: pure, so the figures
// can be checked against known streams without DDS.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mitori::tools {

struct RateStats {
  std::size_t samples = 0;  // in the window
  double rate_hz = 0;       // (samples - 1) / span
  double period_min_s = 0, period_max_s = 0, period_mean_s = 0, period_std_s = 0;
  double bytes_per_s = 0;  // bytes of the samples after the first / span
  double size_mean = 0;
  std::uint64_t size_min = 0, size_max = 0;
  double span_s = 0;
};

class RateWindow {
 public:
  explicit RateWindow(std::size_t window) : capacity_(window < 2 ? 2 : window) { ring_.reserve(capacity_); }
  // Samples must come in time order; an older time (another writer's clock) is clamped.
  void add(std::int64_t time_ns, std::uint64_t bytes);
  RateStats stats() const;
  std::uint64_t total() const { return total_; }

 private:
  struct Entry {
    std::int64_t t;
    std::uint64_t bytes;
  };
  std::size_t capacity_;
  std::vector<Entry> ring_;
  std::size_t next_ = 0;  // where the next entry goes once the ring is full
  std::uint64_t total_ = 0;
};

}  // namespace mitori::tools
