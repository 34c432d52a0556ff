// What the arm and the hand services' nodes share: the driver and setpoint-timing fields of
// their configs, and how their states and health report the setpoint safety (SetpointGuard).
#pragma once

#include <cstdint>
#include <string>

#include "mitori/robot/setpoint_guard.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/rejection_log.hpp"

namespace mitori::actuator {

struct ActuatorConfig {
  std::string driver = "simulated";
  robot::SetpointTiming timing;
};

// driver (only "simulated" is built), period_ms, hold_after_cycles, max_age_cycles.
ActuatorConfig read_actuator_config(runtime::ConfigMap& map);

// "holding (no valid setpoint)" or "following setpoint N", then the rejections by reason and
// the last one's text.
std::string safety_summary(const robot::SetpointGuard& guard, uint64_t following_seq, const runtime::RejectionLog& log);

// The safety fields every actuator state carries (the IDL's ArmState, HandState; their
// last_rejection enum has libs/robot's Rejection order).
template <class State>
void report_safety(State& state, uint32_t flags, uint64_t following_seq, const robot::SetpointGuard& guard) {
  state.limit_flags = flags;
  state.last_setpoint_seq = following_seq;
  state.setpoints_rejected = guard.rejected();
  state.last_rejection = static_cast<decltype(state.last_rejection)>(guard.last_rejection());
}

}  // namespace mitori::actuator
