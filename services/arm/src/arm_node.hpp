// The arm service (thesis: the PA10 component server): a fixed-rate loop on the runner's tick
// (2 ms as the PA10, 1 ms allowed) that takes the newest setpoint of the one commander that
// owns the arm (arm_setpoint has exclusive ownership), steps the ArmSession (the controller's
// safety checks and step, the configured driver) and publishes arm_state every cycle. A driver
// fault holds the arm and makes the health degraded with the fault's reason; the process runs on.
// Real-time loop: no allocation in a cycle with a good setpoint; the state sample is kept.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "mitori/arm/arm_session.hpp"
#include "mitori/actuator/actuator_node.hpp"
#include "mitori/idl/control.h"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/rejection_log.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::arm {

struct ArmConfig {
  uint32_t arm_id = 0;
  double tool_length_m = 0.15;        // flange to the grasp centre of the hand
  actuator::ActuatorConfig actuator;  // driver and setpoint timing
  // Where the simulated arm starts: the model's preferred posture, or with the tool centre
  // point here (base frame: start_height_m above the cell file's environment object), the hand
  // pointing straight down.
  std::optional<Eigen::Vector3d> start_tcp_m;

  static ArmConfig from(runtime::ConfigMap& map);
};

class ArmNode final : public runtime::Service {
 public:
  explicit ArmNode(ArmConfig config);

  void configure(runtime::Context& ctx) override;
  void activate() override;
  void deactivate() override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  runtime::ServiceHealth health() const override;

 private:
  ArmConfig config_;
  ArmSession session_;
  std::optional<mesh::Reader<mitori_control_ArmSetpoint>> setpoints_;
  std::optional<mesh::Writer<mitori_control_ArmState>> states_;
  mitori_control_ArmSetpoint received_{};
  mitori_control_ArmState state_{};
  runtime::RejectionLog rejections_;
  spdlog::logger* log_ = nullptr;
  uint64_t cycles_ = 0;
  uint64_t held_cycles_ = 0;
  uint64_t write_failures_ = 0;
};

}  // namespace mitori::arm
