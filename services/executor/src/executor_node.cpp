#include "executor_node.hpp"

#include <cmath>

#include "mitori/bridge/geometry.hpp"
#include "mitori/bridge/skill.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/robot/grasp.hpp"

namespace mitori::executor {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

ExecutorConfig ExecutorConfig::from(runtime::ConfigMap& m) {
  ExecutorConfig c;
  c.arm_id = static_cast<uint32_t>(m.integer("arm_id", c.arm_id, 0, 15));
  c.hand_id = static_cast<uint32_t>(m.integer("hand_id", c.hand_id, 0, 1));
  c.period_ms = m.number("period_ms", c.period_ms, 0.5, 20.0);
  const auto base = m.triple("arm_base", {c.world_p_arm_base_m.x(), c.world_p_arm_base_m.y(), c.world_p_arm_base_m.z()}, -10, 10);
  c.world_p_arm_base_m = Eigen::Vector3d(base[0], base[1], base[2]);
  const auto task = m.triple("environment", {0, 0, 0}, -10, 10);
  const double yaw = m.number("environment_yaw_rad", 0.0, -M_PI, M_PI);
  c.world_T_task = Eigen::Translation3d(task[0], task[1], task[2]) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  c.grasp_depth_m = m.number("grasp_depth_m", c.grasp_depth_m, 0.0, 0.3);
  c.arm_lost_after_ms = m.number("arm_lost_after_ms", c.arm_lost_after_ms, 5.0, 10000.0);
  c.first_arm_state_ms = m.number("first_arm_state_ms", c.first_arm_state_ms, 0.0, 600000.0);
  c.runner.period_s = c.period_ms * 1e-3;
  c.runner.max_force_n = m.number("max_force_n", c.runner.max_force_n, 1.0, 500.0);
  return c;
}

ExecutorNode::ExecutorNode(ExecutorConfig config)
    : config_(std::move(config)), hand_(config_.hand_id == 0 ? robot::HandModel::right() : robot::HandModel::left()) {
  tcp_T_object_ = robot::nominal_tcp_T_object(config_.grasp_depth_m);
  finger_q_.resize(hand_.fingers.size());  // sized once: the cycle does not allocate
  finger_w_.resize(hand_.fingers.size());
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
    Pending p{c.command_id, {}, Clock::now()};
    if (const auto why = bridge::from_idl(c, p.command)) {
      report(c.command_id, mitori_skill_SKILL_FAILED, "rejected: " + *why);
      return;
    }
    report(c.command_id, mitori_skill_SKILL_ACCEPTED, "");
    const std::lock_guard lock(mutex_);
    queue_.push_back(std::move(p));
  });
  ctx.log.info("executor for arm {} and hand {}, {:.1f} ms cycle; the arm is lost after {:.0f} ms without its state",
               config_.arm_id, config_.hand_id, config_.period_ms, config_.arm_lost_after_ms);
}

std::chrono::nanoseconds ExecutorNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(config_.period_ms * 1e6)));
}

void ExecutorNode::report(uint64_t id, mitori_skill_SkillState state, const std::string& reason) {
  mitori_skill_SubSkillStatus s{};
  s.command_id = id;
  s.header.stamp_ns = dds_time();
  idl::copy_bounded(s.header.frame_id, "task");
  s.state = state;
  idl::copy_bounded(s.reason, reason);
  if (auto st = statuses_->write(s); !st) log_->warn("status write failed: {}", st.message());
}

std::optional<Measurement> ExecutorNode::measure() {
  mesh::SampleInfo info{};
  if (arm_states_->take_latest_into(arm_, info, &arm_)) {
    have_arm_ = true;
    arm_seen_ = Clock::now();
  }
  if (hand_states_->take_latest_into(hand_sample_, info, &hand_sample_)) have_hand_ = true;
  if (!have_arm_) return std::nullopt;
  Measurement m;
  const Eigen::Isometry3d world_T_tcp = Eigen::Translation3d(config_.world_p_arm_base_m) * bridge::from_idl(arm_.base_T_tcp);
  m.task_T_tcp = config_.world_T_task.inverse() * world_T_tcp;
  if (have_hand_) {
    auto& q = finger_q_;
    auto& w = finger_w_;
    for (size_t i = 0; i < hand_.fingers.size(); ++i) {
      const auto& f = hand_sample_.fingers[i];
      for (size_t j = 0; j < robot::kFingerJoints; ++j) q[i][j] = f.joint_position_rad[j];
      w[i] = bridge::from_idl(f.fingertip_wrench);
    }
    on_fingers_ = robot::sum_fingertips(hand_, q, w);
    m.contact_wrench = (on_fingers_ - tare_).rotated(m.task_T_tcp.linear());
  }
  return m;
}

void ExecutorNode::tick(std::chrono::steady_clock::time_point now) {
  auto m = measure();
  if (!running_) {
    std::optional<Pending> next;
    {
      const std::lock_guard lock(mutex_);
      if (queue_.empty()) return;
      // A command that comes before the arm's first state waits for it: services started
      // together discover each other in some hundred milliseconds.
      const double waited_ms = std::chrono::duration<double, std::milli>(now - queue_.front().accepted).count();
      if (!m && waited_ms <= config_.first_arm_state_ms) return;
      next = std::move(queue_.front());
      queue_.pop_front();
    }
    if (!m) {
      report(next->id, mitori_skill_SKILL_FAILED, "no arm state: is the arm service running?");
      log_->error("sub-skill {} failed: no arm state within {:.0f} ms of the command", next->id, config_.first_arm_state_ms);
      ++failed_;
      return;
    }
    if (next->command.starts_free && have_hand_) {
      // Touching nothing, the fingertips feel the object's weight alone: that is the tare.
      tare_ = on_fingers_;
      tared_ = true;
      m->contact_wrench = spatial::Wrench::zero();
    }
    running_.emplace(next->command, config_.runner, tcp_T_object_);
    running_->start(*m);
    running_id_ = next->id;
    report(running_id_, mitori_skill_SKILL_RUNNING, "");
  }
  const double silent_ms = std::chrono::duration<double, std::milli>(now - arm_seen_).count();
  if (silent_ms > config_.arm_lost_after_ms) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "arm lost: no arm_state for %.0f ms (3 liveliness leases)", silent_ms);
    report(running_id_, mitori_skill_SKILL_FAILED, buf);
    log_->error("sub-skill {} failed: {}", running_id_, buf);
    last_outcome_ = buf;
    ++failed_;
    running_.reset();
    return;
  }
  const CycleOutput out = running_->cycle(*m);
  const Eigen::Isometry3d base_T_tcp =
      Eigen::Translation3d(-config_.world_p_arm_base_m) * config_.world_T_task * out.task_T_tcp_setpoint;
  setpoint_.base_T_tcp = bridge::to_idl(base_T_tcp);
  ++setpoint_.stamp.seq;
  setpoint_.stamp.stamp_ns = dds_time();
  setpoint_.valid_until_ns = setpoint_.stamp.stamp_ns + 2 * static_cast<int64_t>(config_.period_ms * 1e6);
  if (auto st = setpoints_->write(setpoint_); !st) log_->warn("setpoint write failed: {}", st.message());
  if (out.outcome == Outcome::kRunning) return;
  const bool ok = out.outcome == Outcome::kSucceeded;
  report(running_id_, ok ? mitori_skill_SKILL_SUCCEEDED : mitori_skill_SKILL_FAILED, running_->reason());
  (ok ? log_->info("sub-skill {} succeeded: {}", running_id_, running_->reason())
      : log_->warn("sub-skill {} failed: {}", running_id_, running_->reason()));
  last_outcome_ = running_->reason();
  ++(ok ? succeeded_ : failed_);
  running_.reset();
}

runtime::ServiceHealth ExecutorNode::health() const {
  std::string detail = std::to_string(succeeded_) + " succeeded, " + std::to_string(failed_) + " failed; " +
                       (running_ ? "running " + std::to_string(running_id_) : std::string("idle")) + "; last: " +
                       last_outcome_;
  if (!have_hand_) detail += "; no hand state (forces read as zero)";
  else if (!tared_) detail += "; not tared yet (no sub-skill started free)";
  return {!have_arm_, detail};
}

}  // namespace mitori::executor
