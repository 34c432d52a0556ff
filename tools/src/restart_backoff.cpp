#include "restart_backoff.hpp"

#include <algorithm>
#include <cmath>

namespace mitori::tools {

std::optional<std::chrono::milliseconds> RestartBackoff::on_exit(bool failed, std::chrono::milliseconds ran) {
  using deploy::RestartPolicy;
  if (restart_.policy == RestartPolicy::never) return std::nullopt;
  if (restart_.policy == RestartPolicy::on_failure && !failed) return std::nullopt;
  const auto healthy = std::chrono::duration<double>(restart_.reset_after_s);
  if (ran >= healthy) crashes_in_a_row_ = 0;
  ++crashes_in_a_row_;
  if (restart_.max_restarts > 0 && crashes_in_a_row_ > restart_.max_restarts) {
    gave_up_ = true;
    return std::nullopt;
  }
  const double delay_s =
      std::min(restart_.max_delay_s, restart_.initial_delay_s * std::pow(2.0, crashes_in_a_row_ - 1));
  return std::chrono::milliseconds(static_cast<int64_t>(std::lround(delay_s * 1000.0)));
}

}  // namespace mitori::tools
