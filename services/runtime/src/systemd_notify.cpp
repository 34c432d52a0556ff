#include "systemd_notify.hpp"

#include <systemd/sd-daemon.h>

namespace mitori::runtime {

SystemdNotifier::SystemdNotifier() {
  uint64_t usec = 0;
  // Half the period between pings, as sd_watchdog_enabled(3) advises: one late wake-up
  // must not look like a hang.
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    interval_ = std::chrono::duration_cast<Clock::duration>(std::chrono::microseconds(usec / 2));
    next_ping_ = Clock::now();
  }
}

void SystemdNotifier::send(const std::string& state) const {
  // The result is not acted on: a service runs the same whether or not anyone listens.
  static_cast<void>(sd_notify(0, state.c_str()));
}

namespace {

// A newline would start another assignment of the notification.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}

}  // namespace

void SystemdNotifier::ready(const std::string& status) const { send("READY=1\nSTATUS=" + one_line(status)); }
void SystemdNotifier::status(const std::string& status) const { send("STATUS=" + one_line(status)); }
void SystemdNotifier::stopping(const std::string& status) const { send("STOPPING=1\nSTATUS=" + one_line(status)); }

void SystemdNotifier::ping(Clock::time_point now, bool alive) {
  if (!watchdog_enabled()) return;
  if (alive) send("WATCHDOG=1");
  next_ping_ = now + interval_;
}

}  // namespace mitori::runtime
