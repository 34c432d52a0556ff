#include "hand_node.hpp"

#include <cmath>

#include "mitori/bridge/control.hpp"
#include "mitori/bridge/geometry.hpp"

namespace mitori::hand {

HandConfig HandConfig::from(runtime::ConfigMap& m) {
  HandConfig c;
  c.hand_id = static_cast<uint32_t>(m.integer("hand_id", c.hand_id, 0, 1));
  c.actuator = actuator::read_actuator_config<HandDriverRegistry>(m);
  return c;
}

namespace {

HandController make_controller(const HandConfig& config) {
  return HandController(config.hand_id == 0 ? robot::HandModel::right() : robot::HandModel::left(),
                        config.actuator.timing);
}

// The simulated fingers start open (a real driver reads where its fingers are).
std::unique_ptr<HandDriver> make_driver(const HandConfig& config) {
  const HandController controller = make_controller(config);
  HandDriverSetup setup;
  for (size_t i = 0; i < controller.fingers(); ++i) setup.initial[i] = controller.model().open_rad;
  return make_hand_driver(config.actuator.driver, setup);
}

}  // namespace

HandNode::HandNode(HandConfig config)
    : config_(std::move(config)), session_(make_controller(config_), make_driver(config_)) {
  simulated_ = dynamic_cast<SimulatedHandDriver*>(&session_.driver());
  state_.hand_id = config_.hand_id;
  state_.finger_count = static_cast<uint8_t>(session_.controller().fingers());
  touch_sample_.hand_id = config_.hand_id;
}

void HandNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  session_.configure();
  setpoints_.emplace(ctx.participant, "hand_setpoint");
  if (simulated_ != nullptr) touch_.emplace(ctx.participant, "hand_contact");
  states_.emplace(ctx.participant, "hand_state");
  const HandController& c = session_.controller();
  ctx.log.info("{} hand (id {}), {} driver, {:.1f} ms cycle, holds after {} cycles without a valid setpoint",
               c.model().name, config_.hand_id, session_.driver().describe(),
               static_cast<double>(config_.actuator.timing.period_ns) * 1e-6,
               config_.actuator.timing.hold_after_cycles);
}

void HandNode::activate() {
  if (const DriverStatus st = session_.activate(dds_time()); !st)
    log_->error("hand driver fault, holding: {}", st.reason());
}

void HandNode::deactivate() { session_.deactivate(); }

std::chrono::nanoseconds HandNode::tick_period() const {
  return std::chrono::nanoseconds(config_.actuator.timing.period_ns);
}

void HandNode::feed_simulated_driver() {
  mesh::SampleInfo info{};
  // Keyed by hand: only this hand's fingertips.
  if (!touch_->take_latest_into(touch_sample_, info, &touch_sample_)) return;
  std::array<spatial::Wrench, kMaxFingers> wrenches{};
  std::array<bool, kMaxFingers> touching{};
  for (size_t i = 0; i < session_.controller().fingers() && i < touch_sample_.finger_count; ++i) {
    wrenches[i] = bridge::from_idl(touch_sample_.fingertip_wrench[i]);
    if (!wrenches[i].all_finite())
      wrenches[i] = spatial::Wrench::zero();  // a broken simulation must not reach the executor
    touching[i] = touch_sample_.in_contact[i];
  }
  simulated_->feel(wrenches, touching);
}

void HandNode::tick(std::chrono::steady_clock::time_point) {
  if (simulated_ != nullptr) feed_simulated_driver();
  mesh::SampleInfo info{};
  received_.hand_id = config_.hand_id;
  const bool got = setpoints_->take_latest_into(received_, info, &received_);
  Setpoint setpoint;
  if (got) setpoint = bridge::from_idl(received_);
  const int64_t now_ns = dds_time();
  const robot::DriverState before = session_.driver_state();
  const HandStep& step = session_.step(got ? &setpoint : nullptr, now_ns);
  if (step.cycle.rejection != robot::Rejection::kNone)
    rejections_.report(*log_, "setpoint", std::string(robot::to_string(step.cycle.rejection)) + ": " + session_.why(),
                       runtime::RejectionLog::Clock::now());
  if (step.status.driver == robot::DriverState::kFault && before != robot::DriverState::kFault)
    log_->error("hand driver fault, holding: {}", step.status.fault);
  ++cycles_;
  if (step.cycle.flags & kFlagHolding) ++held_cycles_;

  state_.stamp.stamp_ns = now_ns;
  ++state_.stamp.seq;
  bridge::to_idl(step, session_.controller().fingers(), state_);
  if (auto st = states_->write(state_); !st && write_failures_++ == 0)
    log_->warn("hand state write failed: {}", st.message());
}

runtime::ServiceHealth HandNode::health() const {
  const HandController& c = session_.controller();
  return actuator::health_of(
      {session_.driver_state(), &session_.fault(),
       std::to_string(cycles_) + " cycles, " + std::to_string(held_cycles_) + " holding", write_failures_},
      actuator::safety_summary(c.guard(), c.following_seq(), rejections_));
}

}  // namespace mitori::hand
