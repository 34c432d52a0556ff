// A service's setup from files that may not load yet (a model file a lab is fixing): not fatal.
// The service keeps running without it, says why once per distinct error in its log, reports
// the problem for its health, and tries again at most once per retry period; when the setup
// succeeds after a failure, it says so.
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <functional>
#include <string>

namespace mitori::runtime {

class RetriedSetup {
 public:
  using Clock = std::chrono::steady_clock;
  // `service` names the service in "models loaded: <service> resumes"; `meanwhile` says what
  // happens to its input until then ("frames are rejected").
  RetriedSetup(std::string service, std::string meanwhile, Clock::duration retry = std::chrono::seconds(5))
      : service_(std::move(service)), meanwhile_(std::move(meanwhile)), retry_(retry) {}

  // Runs `setup` unless the last try was less than a retry period ago; true when it succeeded.
  // The caller checks first whether it has what setup makes.
  bool attempt(const std::function<void()>& setup, spdlog::logger& log, Clock::time_point now);
  // Why the last try failed; empty once it succeeded.
  const std::string& problem() const { return problem_; }

 private:
  std::string service_, meanwhile_;
  Clock::duration retry_;
  Clock::time_point next_try_{};
  std::string problem_;
};

}  // namespace mitori::runtime
