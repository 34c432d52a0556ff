// When a service logs the bad input it rejects: the first rejection of each kind at once (the
// reason with its numbers taken out, so "frame 12: 4x3 but 10 values" and "frame 13: 4x3 but
// 10 values" are one kind), and the same kind again at most once per period, saying how many
// went unlogged. A stream of bad samples costs a line a period, and no kind goes unsaid.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace spdlog {
class logger;
}

namespace mitori::runtime {

class RejectionLog {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RejectionLog(Clock::duration period = std::chrono::seconds(2)) : period_(period) {}

  // Counts one rejection; true when this one should be logged. `unlogged()` then says how
  // many of its kind were not, since the last line about that kind.
  bool note(const std::string& why, Clock::time_point now);
  // note(), and when it says so a warning: "rejected <what>: <why> (N rejected, M more like it
  // since the last report)".
  void report(spdlog::logger& log, const char* what, const std::string& why, Clock::time_point now);
  uint64_t count() const { return count_; }          // every rejection noted, logged or not
  const std::string& last() const { return last_; }  // the reason of the latest one
  uint64_t unlogged() const { return unlogged_; }

  static std::string kind_of(const std::string& why);

 private:
  struct Kind {
    Clock::time_point last_logged;
    uint64_t unlogged = 0;
  };
  Clock::duration period_;
  std::map<std::string, Kind> kinds_;
  uint64_t count_ = 0;
  uint64_t unlogged_ = 0;
  std::string last_;
};

}  // namespace mitori::runtime
