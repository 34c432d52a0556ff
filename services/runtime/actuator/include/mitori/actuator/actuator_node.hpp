// What the arm and the hand services' nodes share: the driver and setpoint-timing fields of
// their configs, and how their health reports the driver and the setpoint safety.
#pragma once

#include <cstdint>
#include <string>

#include "mitori/robot/driver.hpp"
#include "mitori/robot/setpoint_guard.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/rejection_log.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::actuator {

struct ActuatorConfig {
  std::string driver = "simulated";
  robot::SetpointTiming timing;
};

// driver (one of `Registry`'s: the drivers built into this service), period_ms,
// hold_after_cycles, max_age_cycles.
ActuatorConfig read_actuator_fields(runtime::ConfigMap& map);
template <class Registry>
ActuatorConfig read_actuator_config(runtime::ConfigMap& map) {
  ActuatorConfig c = read_actuator_fields(map);
  if (!Registry::has(c.driver))
    throw runtime::ConfigError(map.source() + ": field 'driver', value '" + c.driver +
                               "': not built (built: " + Registry::names() + ")");
  return c;
}

// "holding (no valid setpoint)" or "following setpoint N", then the rejections by reason and
// the last one's text.
std::string safety_summary(const robot::SetpointGuard& guard, uint64_t following_seq, const runtime::RejectionLog& log);

struct ActuatorHealth {
  robot::DriverState driver = robot::DriverState::kUnconfigured;
  const std::string* fault = nullptr;  // "<call>: <reason>" when driver is kFault
  std::string counters;                // "N cycles, M holding"
  uint64_t write_failures = 0;
};
// Degraded on a driver fault (named first, with its reason: it is what an operator must act
// on) or a failed state write; then the counters and the safety summary.
runtime::ServiceHealth health_of(const ActuatorHealth& h, const std::string& safety);

}  // namespace mitori::actuator
