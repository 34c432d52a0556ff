#include "rate_window.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mitori::tools {

void RateWindow::add(std::int64_t time_ns, std::uint64_t bytes) {
  ++total_;
  if (!ring_.empty()) {
    const auto& last = ring_[(next_ + ring_.size() - 1) % ring_.size()];
    time_ns = std::max(time_ns, last.t);
  }
  if (ring_.size() < capacity_) {
    ring_.push_back({time_ns, bytes});
    next_ = ring_.size() % capacity_;
  } else {
    ring_[next_] = {time_ns, bytes};
    next_ = (next_ + 1) % capacity_;
  }
}

RateStats RateWindow::stats() const {
  RateStats s;
  s.samples = ring_.size();
  if (ring_.empty()) return s;
  const std::size_t n = ring_.size();
  const std::size_t first = n < capacity_ ? 0 : next_;
  auto at = [&](std::size_t i) -> const Entry& { return ring_[(first + i) % n]; };
  std::uint64_t size_sum = 0;
  s.size_min = std::numeric_limits<std::uint64_t>::max();
  for (std::size_t i = 0; i < n; ++i) {
    size_sum += at(i).bytes;
    s.size_min = std::min(s.size_min, at(i).bytes);
    s.size_max = std::max(s.size_max, at(i).bytes);
  }
  s.size_mean = static_cast<double>(size_sum) / static_cast<double>(n);
  if (n < 2) return s;
  s.span_s = static_cast<double>(at(n - 1).t - at(0).t) * 1e-9;
  // Welford over the periods: one pass, no loss of precision at 10 kHz.
  double mean = 0, m2 = 0;
  double lo = std::numeric_limits<double>::max(), hi = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double p = static_cast<double>(at(i).t - at(i - 1).t) * 1e-9;
    lo = std::min(lo, p);
    hi = std::max(hi, p);
    const double d = p - mean;
    mean += d / static_cast<double>(i);
    m2 += d * (p - mean);
  }
  s.period_min_s = lo;
  s.period_max_s = hi;
  s.period_mean_s = mean;
  s.period_std_s = n > 2 ? std::sqrt(m2 / static_cast<double>(n - 2)) : 0;
  if (s.span_s > 0) {
    s.rate_hz = static_cast<double>(n - 1) / s.span_s;
    s.bytes_per_s = static_cast<double>(size_sum - at(0).bytes) / s.span_s;
  }
  return s;
}

}  // namespace mitori::tools
