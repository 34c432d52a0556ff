#include "executor_node.hpp"

#include <cmath>

#include "mitori/bridge/geometry.hpp"
#include "mitori/bridge/skill.hpp"
#include "mitori/cell/geometry.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/robot/grasp.hpp"
#include "mitori/runtime/logging.hpp"

namespace mitori::executor {

ExecutorConfig ExecutorConfig::from(runtime::ConfigMap& m) {
  ExecutorConfig c;
  auto& s = c.session;
  c.arm_id = static_cast<uint32_t>(m.integer("arm_id", c.arm_id, 0, 15));
  c.hand_id = static_cast<uint32_t>(m.integer("hand_id", c.hand_id, 0, 1));
  c.period_ms = m.number("period_ms", c.period_ms, 0.5, 20.0);
  // Where the arm stands and where the environment object (the task frame) is believed to be.
  const cell::CellGeometry geometry =
      cell::load_cell_geometry(cell::configured_file(m.text("cell", "", 4096), m.source(), cell::kCellFile));
  s.world_p_arm_base_m = geometry.world_p_arm_base_m;
  s.world_T_task = geometry.world_T_environment();
  c.grasp_depth_m = m.number("grasp_depth_m", c.grasp_depth_m, 0.0, 0.3);
  s.arm_lost_after_ms = m.number("arm_lost_after_ms", s.arm_lost_after_ms, 5.0, 10000.0);
  s.first_arm_state_ms = m.number("first_arm_state_ms", s.first_arm_state_ms, 0.0, 600000.0);
  s.progress_every_ms = m.number("progress_every_ms", s.progress_every_ms, 1.0, 60000.0);
  s.runner.period_s = c.period_ms * 1e-3;
  s.runner.max_force_n = m.number("max_force_n", s.runner.max_force_n, 1.0, 500.0);
  s.hand = c.hand_id == 0 ? robot::HandModel::right() : robot::HandModel::left();
  s.tcp_T_object = robot::nominal_tcp_T_object(c.grasp_depth_m);
  return c;
}

ExecutorNode::ExecutorNode(ExecutorConfig config) : config_(std::move(config)), session_(config_.session) {
  finger_q_.resize(config_.session.hand.fingers.size());  // sized once: the cycle does not allocate
  finger_w_.resize(config_.session.hand.fingers.size());
  setpoint_.arm_id = config_.arm_id;
  setpoint_.mode = mitori_control_ARM_CARTESIAN_POSE;
  arm_.arm_id = config_.arm_id;
  hand_sample_.hand_id = config_.hand_id;
}

void ExecutorNode::configure(runtime::Context& ctx) {
  log_ = &ctx.log;
  commands_.emplace(ctx.participant, "skill_command");
  arm_states_.emplace(ctx.participant, "arm_state");
  hand_states_.emplace(ctx.participant, "hand_state");
  setpoints_.emplace(ctx.participant, "arm_setpoint");
  statuses_.emplace(ctx.participant, "skill_status");
  ctx.dispatcher.on_data<mitori_skill_SubSkillCommand>(*commands_, [this](const auto& c, const auto&) {
    skill::SkillCommand command;
    if (const auto why = bridge::from_idl(c, command)) {
      skill::Status refused{c.command_id, skill::State::kFailed, 0, {}, "rejected: " + *why};
      const std::lock_guard lock(mutex_);  // the status writer's sample is the tick's too
      publish(refused);
      return;
    }
    const std::lock_guard lock(mutex_);
    accepted_.push_back({c.command_id, std::move(command), Clock::now()});
  });
  ctx.log.info("executor for arm {} and hand {}, {:.1f} ms cycle; the arm is lost after {:.0f} ms without its state",
               config_.arm_id, config_.hand_id, config_.period_ms, config_.session.arm_lost_after_ms);
}

std::chrono::nanoseconds ExecutorNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(config_.period_ms * 1e6)));
}

void ExecutorNode::publish(const skill::Status& s) {
  bridge::to_idl(s, status_);
  status_.header.stamp_ns = dds_time();
  idl::copy_bounded(status_.header.frame_id, "task");
  if (auto st = statuses_->write(status_); !st) log_->warn("status write failed: {}", st.message());
}

void ExecutorNode::tick(Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  while (!accepted_.empty()) {
    auto& a = accepted_.front();
    publish(session_.accept(a.id, std::move(a.command), a.at));
    accepted_.pop_front();
  }
  mesh::SampleInfo info{};
  SessionInputs in;
  Eigen::Isometry3d base_T_tcp;
  if (arm_states_->take_latest_into(arm_, info, &arm_)) {
    base_T_tcp = bridge::from_idl(arm_.base_T_tcp);
    in.arm_base_T_tcp = &base_T_tcp;
  }
  HandReading hand;
  if (hand_states_->take_latest_into(hand_sample_, info, &hand_sample_)) {
    for (size_t i = 0; i < finger_q_.size(); ++i) {
      const auto& f = hand_sample_.fingers[i];
      for (size_t j = 0; j < robot::kFingerJoints; ++j) finger_q_[i][j] = f.joint_position_rad[j];
      finger_w_[i] = bridge::from_idl(f.fingertip_wrench);
    }
    hand = {finger_q_, finger_w_};
    in.hand = &hand;
  }
  const SessionOutputs& out = session_.step(in, now);
  if (out.base_T_tcp_setpoint) {
    setpoint_.base_T_tcp = bridge::to_idl(*out.base_T_tcp_setpoint);
    ++setpoint_.stamp.seq;
    setpoint_.stamp.stamp_ns = dds_time();
    setpoint_.valid_until_ns = setpoint_.stamp.stamp_ns + 2 * static_cast<int64_t>(config_.period_ms * 1e6);
    if (auto st = setpoints_->write(setpoint_); !st) log_->warn("setpoint write failed: {}", st.message());
  }
  for (const auto& s : out.statuses) publish(s);
  runtime::log_notes(*log_, out.notes);
  // Health is read from another thread: the summary is rebuilt when something it says changed.
  const unsigned seen = (session_.has_arm() ? 1u : 0u) | (session_.has_hand() ? 2u : 0u) | (session_.tared() ? 4u : 0u);
  if (!out.statuses.empty() || !out.notes.empty() || seen != seen_) {
    seen_ = seen;
    const std::lock_guard summary_lock(summary_mutex_);
    summary_ = session_.summary();
    no_arm_ = !session_.has_arm();
  }
}

runtime::ServiceHealth ExecutorNode::health() const {
  const std::lock_guard lock(summary_mutex_);
  return {no_arm_, summary_};
}

}  // namespace mitori::executor
