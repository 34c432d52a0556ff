// The hand service (thesis: the VxWorks finger controller): the arm service's loop for a
// multi-finger hand with a 6-axis force/torque sensor on each fingertip. It takes the newest
// setpoint of the commander that owns the hand (hand_setpoint, exclusive ownership), runs the
// HandSession (the HandController and the configured driver) and publishes hand_state (joints,
// fingertip wrenches, contact) every cycle. Only with the simulated driver does it read the
// world's hand_contact, which is that driver's fingertip input. A driver fault holds the
// fingers and makes the health degraded with the fault's reason.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "mitori/hand/hand_session.hpp"
#include "mitori/actuator/actuator_node.hpp"
#include "mitori/idl/control.h"
#include "mitori/idl/sim.h"
#include "mitori/mesh/reader.hpp"
#include "mitori/mesh/writer.hpp"
#include "mitori/runtime/config.hpp"
#include "mitori/runtime/rejection_log.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::hand {

struct HandConfig {
  uint32_t hand_id = 0;               // 0 right (4 fingers), 1 left (3 fingers)
  actuator::ActuatorConfig actuator;  // driver and setpoint timing

  static HandConfig from(runtime::ConfigMap& map);
};

class HandNode final : public runtime::Service {
 public:
  explicit HandNode(HandConfig config);

  void configure(runtime::Context& ctx) override;
  void activate() override;
  void deactivate() override;
  void tick(std::chrono::steady_clock::time_point now) override;
  std::chrono::nanoseconds tick_period() const override;
  runtime::ServiceHealth health() const override;

 private:
  void feed_simulated_driver();

  HandConfig config_;
  HandSession session_;
  SimulatedHandDriver* simulated_ = nullptr;  // the session's driver when config chose it
  std::optional<mesh::Reader<mitori_control_HandSetpoint>> setpoints_;
  std::optional<mesh::Reader<mitori_sim_HandContact>> touch_;
  std::optional<mesh::Writer<mitori_control_HandState>> states_;
  mitori_control_HandSetpoint received_{};
  mitori_sim_HandContact touch_sample_{};
  mitori_control_HandState state_{};
  runtime::RejectionLog rejections_;
  spdlog::logger* log_ = nullptr;
  uint64_t cycles_ = 0;
  uint64_t held_cycles_ = 0;
  uint64_t write_failures_ = 0;
};

}  // namespace mitori::hand
