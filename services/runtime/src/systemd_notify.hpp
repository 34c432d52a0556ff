// The service's side of a systemd Type=notify unit: readiness, status, stopping, and the
// watchdog. Without a notify socket (not under systemd, or under `mitori launch`) each call
// does nothing, so the runner calls them unconditionally.
#pragma once

#include <chrono>
#include <string>

namespace mitori::runtime {

class SystemdNotifier {
 public:
  using Clock = std::chrono::steady_clock;

  // Reads WATCHDOG_USEC and WATCHDOG_PID: the watchdog is on only when they name this process.
  SystemdNotifier();

  void ready(const std::string& status) const;     // READY=1 with STATUS=
  void status(const std::string& status) const;    // STATUS=
  void stopping(const std::string& status) const;  // STOPPING=1 with STATUS=

  bool watchdog_enabled() const { return interval_ > Clock::duration::zero(); }
  // When the next ping is due; Clock::time_point::max() when the watchdog is off.
  Clock::time_point next_ping() const { return next_ping_; }
  // The watchdog's period: what a hang must last for systemd to act.
  Clock::duration timeout() const { return 2 * interval_; }
  // WATCHDOG=1 when `alive`; either way the next ping is due half a period from `now`.
  void ping(Clock::time_point now, bool alive);

 private:
  void send(const std::string& state) const;

  Clock::duration interval_{};
  Clock::time_point next_ping_ = Clock::time_point::max();
};

}  // namespace mitori::runtime
