#include "arm_node.hpp"

#include <cmath>
#include <cstdio>

#include "mitori/bridge/control.hpp"
#include "mitori/bridge/geometry.hpp"
#include "mitori/robot/kinematics.hpp"

namespace mitori::arm {

ArmConfig ArmConfig::from(runtime::ConfigMap& m) {
  ArmConfig c;
  c.arm_id = static_cast<uint32_t>(m.integer("arm_id", c.arm_id, 0, 15));
  c.tool_length_m = m.number("tool_length_m", c.tool_length_m, 0.0, 0.5);
  c.actuator = actuator::read_actuator_config(m);
  const std::string posture = m.text("start_posture", "preferred", 16);
  const auto tcp = m.triple("start_tcp", {0.55, 0.0, 0.2}, -2.0, 2.0);
  if (posture == "tcp") c.start_tcp_m = Eigen::Vector3d(tcp[0], tcp[1], tcp[2]);
  else if (posture != "preferred")
    throw runtime::ConfigError(m.source() + ": field 'start_posture', value '" + posture + "': must be preferred or tcp");
  return c;
}

ArmNode::ArmNode(ArmConfig config)
    : config_(std::move(config)), controller_(robot::ArmModel::pa10(config_.tool_length_m), config_.actuator.timing) {
  robot::JointMotion initial;
  initial.q_rad = controller_.model().preferred_rad;
  if (config_.start_tcp_m) {
    Eigen::Isometry3d base_T_tcp = Eigen::Isometry3d::Identity();
    base_T_tcp.translation() = *config_.start_tcp_m;
    base_T_tcp.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // pointing down
    robot::IkOptions far;
    far.max_iterations = 3000;  // from the preferred posture, not from a neighbouring setpoint
    const robot::IkResult ik = robot::inverse(controller_.model(), base_T_tcp, initial.q_rad, far);
    if (!ik.converged) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "start_tcp (%.3f, %.3f, %.3f) m, pointing down, is out of the arm's reach",
                    config_.start_tcp_m->x(), config_.start_tcp_m->y(), config_.start_tcp_m->z());
      throw runtime::ConfigError(buf);
    }
    initial.q_rad = ik.q_rad;
  }
  driver_ = make_arm_driver(config_.actuator.driver, initial);
  state_.arm_id = config_.arm_id;
}

void ArmNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  setpoints_.emplace(ctx.participant, "arm_setpoint");
  states_.emplace(ctx.participant, "arm_state");
  ctx.log.info("{} arm, {} driver, {:.1f} ms cycle, holds after {} cycles without a valid setpoint, rejects "
               "setpoints older than {} cycles",
               controller_.model().name, driver_->describe(), static_cast<double>(config_.actuator.timing.period_ns) * 1e-6,
               config_.actuator.timing.hold_after_cycles, config_.actuator.timing.max_age_cycles);
}

void ArmNode::activate() { controller_.start(driver_->read()); }

std::chrono::nanoseconds ArmNode::tick_period() const { return std::chrono::nanoseconds(config_.actuator.timing.period_ns); }

void ArmNode::tick(std::chrono::steady_clock::time_point) {
  mesh::SampleInfo info{};
  const bool got = setpoints_->take_latest_into(received_, info);
  Setpoint setpoint;
  if (got) setpoint = bridge::from_idl(received_);
  const int64_t now_ns = dds_time();
  const CycleResult r = controller_.cycle(got ? &setpoint : nullptr, now_ns, why_);
  if (r.rejection != robot::Rejection::kNone)
    rejections_.report(*log_, "setpoint", std::string(robot::to_string(r.rejection)) + ": " + why_,
                       runtime::RejectionLog::Clock::now());
  driver_->write(r.command);
  const robot::JointMotion measured = driver_->read();
  ++cycles_;
  if (r.flags & kFlagHolding) ++held_cycles_;

  state_.stamp.stamp_ns = now_ns;
  ++state_.stamp.seq;
  state_.mode = bridge::to_idl(r.mode);
  for (int i = 0; i < robot::kJoints; ++i) {
    state_.joint_position_rad[i] = measured.q_rad[i];
    state_.joint_velocity_rad_s[i] = measured.v_rad_s[i];
  }
  state_.base_T_tcp = bridge::to_idl(robot::forward(controller_.model(), measured.q_rad));
  actuator::report_safety(state_, r.flags, controller_.following_seq(), controller_.guard());
  if (auto st = states_->write(state_); !st && write_failures_++ == 0)
    log_->warn("arm state write failed: {}", st.message());
}

runtime::ServiceHealth ArmNode::health() const {
  return {write_failures_ > 0, std::to_string(cycles_) + " cycles, " + std::to_string(held_cycles_) + " holding; " +
                                   actuator::safety_summary(controller_.guard(), controller_.following_seq(), rejections_)};
}

}  // namespace mitori::arm
