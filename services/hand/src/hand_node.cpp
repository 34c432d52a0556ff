#include "hand_node.hpp"

#include <cmath>

#include "mitori/bridge/control.hpp"
#include "mitori/bridge/geometry.hpp"

namespace mitori::hand {

HandConfig HandConfig::from(runtime::ConfigMap& m) {
  HandConfig c;
  c.hand_id = static_cast<uint32_t>(m.integer("hand_id", c.hand_id, 0, 1));
  c.actuator = actuator::read_actuator_config(m);
  return c;
}

HandNode::HandNode(HandConfig config)
    : config_(std::move(config)),
      controller_(config_.hand_id == 0 ? robot::HandModel::right() : robot::HandModel::left(), config_.actuator.timing) {
  FingerArray open{};
  for (size_t i = 0; i < controller_.fingers(); ++i) open[i] = controller_.model().open_rad;
  driver_ = std::make_unique<SimulatedHandDriver>(open);
  state_.hand_id = config_.hand_id;
  state_.finger_count = static_cast<uint8_t>(controller_.fingers());
  touch_sample_.hand_id = config_.hand_id;
}

void HandNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  setpoints_.emplace(ctx.participant, "hand_setpoint");
  touch_.emplace(ctx.participant, "hand_contact");
  states_.emplace(ctx.participant, "hand_state");
  ctx.log.info("{} hand (id {}), {} driver, {:.1f} ms cycle, holds after {} cycles without a valid setpoint",
               controller_.model().name, config_.hand_id, driver_->describe(),
               static_cast<double>(config_.actuator.timing.period_ns) * 1e-6, config_.actuator.timing.hold_after_cycles);
}

void HandNode::activate() { controller_.start(driver_->read().q_rad); }

std::chrono::nanoseconds HandNode::tick_period() const { return std::chrono::nanoseconds(config_.actuator.timing.period_ns); }

void HandNode::take_touch() {
  mesh::SampleInfo info{};
  // Keyed by hand: only this hand's fingertips.
  if (!touch_->take_latest_into(touch_sample_, info, &touch_sample_)) return;
  std::array<spatial::Wrench, kMaxFingers> wrenches{};
  std::array<bool, kMaxFingers> touching{};
  for (size_t i = 0; i < controller_.fingers() && i < touch_sample_.finger_count; ++i) {
    wrenches[i] = bridge::from_idl(touch_sample_.fingertip_wrench[i]);
    if (!wrenches[i].all_finite()) wrenches[i] = spatial::Wrench::zero();  // a broken simulation must not reach the executor
    touching[i] = touch_sample_.in_contact[i];
  }
  driver_->feel(wrenches, touching);
}

void HandNode::tick(std::chrono::steady_clock::time_point) {
  take_touch();
  mesh::SampleInfo info{};
  received_.hand_id = config_.hand_id;
  const bool got = setpoints_->take_latest_into(received_, info, &received_);
  Setpoint setpoint;
  if (got) setpoint = bridge::from_idl(received_);
  const int64_t now_ns = dds_time();
  const HandReading before = driver_->read();
  const CycleResult r = controller_.cycle(got ? &setpoint : nullptr, now_ns, before.in_contact, why_);
  if (r.rejection != robot::Rejection::kNone)
    rejections_.report(*log_, "setpoint", std::string(robot::to_string(r.rejection)) + ": " + why_,
                       runtime::RejectionLog::Clock::now());
  driver_->write({r.command, r.mode, r.grasp_force_n});
  const HandReading now = driver_->read();
  ++cycles_;

  state_.stamp.stamp_ns = now_ns;
  ++state_.stamp.seq;
  state_.mode = bridge::to_idl(r.mode);
  for (size_t i = 0; i < controller_.fingers(); ++i) {
    auto& f = state_.fingers[i];
    for (size_t j = 0; j < robot::kFingerJoints; ++j) f.joint_position_rad[j] = now.q_rad[i][j];
    f.fingertip_wrench = bridge::to_idl(now.fingertip_wrench[i]);
    f.in_contact = now.in_contact[i];
  }
  actuator::report_safety(state_, r.flags, controller_.following_seq(), controller_.guard());
  if (auto st = states_->write(state_); !st && write_failures_++ == 0)
    log_->warn("hand state write failed: {}", st.message());
}

runtime::ServiceHealth HandNode::health() const {
  return {write_failures_ > 0, std::to_string(cycles_) + " cycles; " +
                                   actuator::safety_summary(controller_.guard(), controller_.following_seq(), rejections_)};
}

}  // namespace mitori::hand
