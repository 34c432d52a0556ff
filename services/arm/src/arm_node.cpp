#include "arm_node.hpp"

#include <cmath>
#include <cstdio>

#include "mitori/bridge/control.hpp"
#include "mitori/bridge/geometry.hpp"
#include "mitori/cell/geometry.hpp"
#include "mitori/robot/kinematics.hpp"

namespace mitori::arm {

ArmConfig ArmConfig::from(runtime::ConfigMap& m) {
  ArmConfig c;
  c.arm_id = static_cast<uint32_t>(m.integer("arm_id", c.arm_id, 0, 15));
  c.tool_length_m = m.number("tool_length_m", c.tool_length_m, 0.0, 0.5);
  c.actuator = actuator::read_actuator_config<ArmDriverRegistry>(m);
  const std::string posture = m.text("start_posture", "preferred", 16);
  const double height_m = m.number("start_height_m", 0.2, 0.0, 1.0);
  const cell::CellGeometry geometry =
      cell::load_cell_geometry(cell::configured_file(m.text("cell", "", 4096), m.source(), cell::kCellFile));
  if (posture == "tcp")  // above the environment object, in the base frame (whose axes are the world's)
    c.start_tcp_m = geometry.world_p_environment_m - geometry.world_p_arm_base_m + Eigen::Vector3d(0, 0, height_m);
  else if (posture != "preferred")
    throw runtime::ConfigError(m.source() + ": field 'start_posture', value '" + posture +
                               "': must be preferred or tcp");
  return c;
}

namespace {

// Where the simulated arm starts (a real driver reads where its arm is).
robot::JointMotion start_joints(const ArmConfig& config, const robot::ArmModel& model) {
  robot::JointMotion initial;
  initial.q_rad = model.preferred_rad;
  if (!config.start_tcp_m) return initial;
  Eigen::Isometry3d base_T_tcp = Eigen::Isometry3d::Identity();
  base_T_tcp.translation() = *config.start_tcp_m;
  base_T_tcp.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // pointing down
  robot::IkOptions far;
  far.max_iterations = 3000;  // from the preferred posture, not from a neighbouring setpoint
  const robot::IkResult ik = robot::inverse(model, base_T_tcp, initial.q_rad, far);
  if (!ik.converged) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "start_tcp (%.3f, %.3f, %.3f) m, pointing down, is out of the arm's reach",
                  config.start_tcp_m->x(), config.start_tcp_m->y(), config.start_tcp_m->z());
    throw runtime::ConfigError(buf);
  }
  initial.q_rad = ik.q_rad;
  return initial;
}

ArmController make_controller(const ArmConfig& config) {
  return ArmController(robot::ArmModel::pa10(config.tool_length_m), config.actuator.timing);
}

}  // namespace

ArmNode::ArmNode(ArmConfig config)
    : config_(std::move(config)),
      session_(make_controller(config_),
               make_arm_driver(config_.actuator.driver,
                               {start_joints(config_, robot::ArmModel::pa10(config_.tool_length_m))})) {
  state_.arm_id = config_.arm_id;
}

void ArmNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  session_.configure();
  setpoints_.emplace(ctx.participant, "arm_setpoint");
  states_.emplace(ctx.participant, "arm_state");
  ctx.log.info(
      "{} arm, {} driver, {:.1f} ms cycle, holds after {} cycles without a valid setpoint, rejects "
      "setpoints older than {} cycles",
      session_.controller().model().name, session_.driver().describe(),
      static_cast<double>(config_.actuator.timing.period_ns) * 1e-6, config_.actuator.timing.hold_after_cycles,
      config_.actuator.timing.max_age_cycles);
}

void ArmNode::activate() {
  if (const DriverStatus st = session_.activate(dds_time()); !st)
    log_->error("arm driver fault, holding: {}", st.reason());
}

// The brakes go on before the runner stops the dispatcher and the readers go away.
void ArmNode::deactivate() { session_.deactivate(); }

std::chrono::nanoseconds ArmNode::tick_period() const {
  return std::chrono::nanoseconds(config_.actuator.timing.period_ns);
}

void ArmNode::tick(std::chrono::steady_clock::time_point) {
  mesh::SampleInfo info{};
  const bool got = setpoints_->take_latest_into(received_, info);
  Setpoint setpoint;
  if (got) setpoint = bridge::from_idl(received_);
  const int64_t now_ns = dds_time();
  const robot::DriverState before = session_.driver_state();
  const ArmStep& step = session_.step(got ? &setpoint : nullptr, now_ns);
  if (step.cycle.rejection != robot::Rejection::kNone)
    rejections_.report(*log_, "setpoint", std::string(robot::to_string(step.cycle.rejection)) + ": " + session_.why(),
                       runtime::RejectionLog::Clock::now());
  if (step.status.driver == robot::DriverState::kFault && before != robot::DriverState::kFault)
    log_->error("arm driver fault, holding: {}", step.status.fault);
  ++cycles_;
  if (step.cycle.flags & kFlagHolding) ++held_cycles_;

  state_.stamp.stamp_ns = now_ns;
  ++state_.stamp.seq;
  bridge::to_idl(step, state_);
  if (auto st = states_->write(state_); !st && write_failures_++ == 0)
    log_->warn("arm state write failed: {}", st.message());
}

runtime::ServiceHealth ArmNode::health() const {
  const ArmController& c = session_.controller();
  return actuator::health_of(
      {session_.driver_state(), &session_.fault(),
       std::to_string(cycles_) + " cycles, " + std::to_string(held_cycles_) + " holding", write_failures_},
      actuator::safety_summary(c.guard(), c.following_seq(), rejections_));
}

}  // namespace mitori::arm
