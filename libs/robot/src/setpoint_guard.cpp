#include "mitori/robot/setpoint_guard.hpp"

#include <cstdio>

namespace mitori::robot {

namespace {

std::string ms(int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f ms", static_cast<double>(ns) * 1e-6);
  return buf;
}

}  // namespace

std::string_view to_string(Rejection r) {
  switch (r) {
    case Rejection::kNone: return "none";
    case Rejection::kNonFinite: return "non-finite";
    case Rejection::kStale: return "stale";
    case Rejection::kFromTheFuture: return "from the future";
    case Rejection::kExpired: return "expired";
    case Rejection::kNotNewer: return "not newer";
    case Rejection::kUnknownMode: return "unknown mode";
    case Rejection::kOutOfLimits: return "out of limits";
    case Rejection::kOutOfWorkspace: return "out of workspace";
  }
  return "unknown";
}

std::string SetpointTiming::problem() const {
  if (period_ns < 100'000 || period_ns > 100'000'000) return "period must be 0.1 to 100 ms, not " + ms(period_ns);
  if (hold_after_cycles < 1) return "hold_after_cycles must be at least 1";
  if (max_age_cycles < 1) return "max_age_cycles must be at least 1";
  return {};
}

Rejection SetpointGuard::check_timing(int64_t stamp_ns, int64_t valid_until_ns, int64_t now_ns,
                                      std::string& why) const {
  const int64_t max_age = timing_.max_age_cycles * timing_.period_ns;
  const int64_t age = now_ns - stamp_ns;
  if (age > max_age) {
    why = "stamped " + ms(age) + " ago, more than " + ms(max_age);
    return Rejection::kStale;
  }
  if (-age > max_age) {
    why = "stamped " + ms(-age) + " ahead of this clock";
    return Rejection::kFromTheFuture;
  }
  // 0: the sender promises nothing beyond the age limit.
  if (valid_until_ns != 0 && valid_until_ns < now_ns) {
    why = "valid until " + ms(now_ns - valid_until_ns) + " ago";
    return Rejection::kExpired;
  }
  if (stamp_ns <= last_stamp_ns_) {
    why = "stamped " + ms(last_stamp_ns_ - stamp_ns) + " before the setpoint already accepted";
    return Rejection::kNotNewer;
  }
  return Rejection::kNone;
}

void SetpointGuard::accept(int64_t stamp_ns) {
  last_stamp_ns_ = stamp_ns;
  accepted_this_cycle_ = true;
}

void SetpointGuard::reject(Rejection r) {
  ++rejected_;
  ++counts_[static_cast<size_t>(r)];
  last_ = r;
}

bool SetpointGuard::end_cycle() {
  cycles_without_ = accepted_this_cycle_ ? 0 : (holding() ? cycles_without_ : cycles_without_ + 1);
  accepted_this_cycle_ = false;
  return holding();
}

std::string SetpointGuard::summary() const {
  std::string s;
  for (size_t i = 1; i < kRejectionKinds; ++i) {
    if (counts_[i] == 0) continue;
    if (!s.empty()) s += ", ";
    s += std::to_string(counts_[i]) + " " + std::string(to_string(static_cast<Rejection>(i)));
  }
  return s.empty() ? "none" : s;
}

}  // namespace mitori::robot
