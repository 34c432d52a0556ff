#include "mitori/actuator/actuator_node.hpp"

#include <cmath>

namespace mitori::actuator {

ActuatorConfig read_actuator_fields(runtime::ConfigMap& m) {
  ActuatorConfig c;
  c.driver = m.text("driver", c.driver, 32);
  const double period_ms = m.number("period_ms", 2.0, 0.5, 20.0);
  c.timing.period_ns = static_cast<int64_t>(std::llround(period_ms * 1e6));
  c.timing.hold_after_cycles = static_cast<int>(m.integer("hold_after_cycles", c.timing.hold_after_cycles, 1, 100));
  c.timing.max_age_cycles = static_cast<int>(m.integer("max_age_cycles", c.timing.max_age_cycles, 1, 100));
  return c;
}

std::string safety_summary(const robot::SetpointGuard& g, uint64_t following_seq, const runtime::RejectionLog& log) {
  std::string s = (g.holding() ? std::string("holding (no valid setpoint)")
                               : "following setpoint " + std::to_string(following_seq)) +
                  "; rejected: " + g.summary();
  if (!log.last().empty()) s += "; last: " + log.last();
  return s;
}

runtime::ServiceHealth health_of(const ActuatorHealth& h, const std::string& safety) {
  runtime::ServiceHealth out;
  if (h.driver == robot::DriverState::kFault)
    out.detail = "driver fault, holding: " + (h.fault ? *h.fault : std::string("?")) + "; ";
  else if (h.driver != robot::DriverState::kActive)
    out.detail = "driver " + std::string(robot::to_string(h.driver)) + "; ";
  if (h.write_failures > 0) out.detail += std::to_string(h.write_failures) + " state writes failed; ";
  out.detail += h.counters + "; " + safety;
  out.degraded = h.driver != robot::DriverState::kActive || h.write_failures > 0;
  return out;
}

}  // namespace mitori::actuator
