// The safety rules every actuator service applies to the setpoints it receives, before any of
// them moves anything (modelled on the PA10's and Franka's own watchdogs, not on DDS QoS:
// deadline and liveliness only raise diagnostics):
//   - a setpoint stamped more than `max_age_cycles` periods ago is stale, one stamped in the
//     future (beyond the same margin: clocks of two hosts) is refused too, one past its
//     valid_until is expired, one not newer than the last accepted is a replay;
//   - after `hold_after_cycles` cycles without a valid setpoint the actuator holds.
// The caller adds its own checks (finite values, limits, workspace) and reports each
// rejection through `reject`, so the counts cover every reason. Pure: no clock, times are given.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mitori::robot {

enum class Rejection : uint8_t {
  kNone,
  kNonFinite,      // a NaN or infinite value, or a rotation that is not one
  kStale,          // stamped too long ago
  kFromTheFuture,  // stamped ahead of this clock by more than the age limit
  kExpired,        // past its valid_until
  kNotNewer,       // not newer than the setpoint already accepted
  kUnknownMode,
  kOutOfLimits,     // a joint target outside its range, or a force above the maximum
  kOutOfWorkspace,  // a Cartesian target out of reach, or with no joint solution
};
inline constexpr size_t kRejectionKinds = 9;
std::string_view to_string(Rejection r);

struct SetpointTiming {
  int64_t period_ns = 2'000'000;  // the actuator's cycle (PA10: 2 ms)
  int hold_after_cycles = 3;
  int max_age_cycles = 2;

  std::string problem() const;  // empty when sound
};

class SetpointGuard {
 public:
  explicit SetpointGuard(SetpointTiming timing) : timing_(timing) {}

  // The timing rules; kNone when the setpoint may go on to the caller's checks. `why` gets the
  // numbers when it is not (only then: no allocation for a good setpoint).
  Rejection check_timing(int64_t stamp_ns, int64_t valid_until_ns, int64_t now_ns, std::string& why) const;

  void accept(int64_t stamp_ns);
  void reject(Rejection r);
  // Once per cycle, after any setpoint of the cycle went through accept or reject. True while
  // holding: no valid setpoint for `hold_after_cycles` cycles (or none yet).
  bool end_cycle();

  bool holding() const { return cycles_without_ >= timing_.hold_after_cycles; }
  uint64_t rejected() const { return rejected_; }
  uint64_t rejected(Rejection r) const { return counts_[static_cast<size_t>(r)]; }
  Rejection last_rejection() const { return last_; }
  const SetpointTiming& timing() const { return timing_; }
  // "3 stale, 1 out of limits" or "none".
  std::string summary() const;

 private:
  SetpointTiming timing_;
  bool accepted_this_cycle_ = false;
  int cycles_without_ = 1 << 20;  // holding until the first valid setpoint
  int64_t last_stamp_ns_ = INT64_MIN;
  uint64_t rejected_ = 0;
  std::array<uint64_t, kRejectionKinds> counts_{};
  Rejection last_ = Rejection::kNone;
};

}  // namespace mitori::robot
