#include "mitori/runtime/retried_setup.hpp"

namespace mitori::runtime {

bool RetriedSetup::attempt(const std::function<void()>& setup, spdlog::logger& log, Clock::time_point now) {
  if (now < next_try_) return false;
  next_try_ = now + retry_;
  try {
    setup();
  } catch (const std::exception& e) {
    if (problem_ != e.what())
      log.error("{} ({} until it loads; tried again every {} s)", e.what(), meanwhile_,
                std::chrono::duration_cast<std::chrono::seconds>(retry_).count());
    problem_ = e.what();
    return false;
  }
  if (!problem_.empty()) log.info("models loaded: {} resumes", service_);
  problem_.clear();
  return true;
}

}  // namespace mitori::runtime
