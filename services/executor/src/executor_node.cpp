#include "executor_node.hpp"

#include <cmath>

#include "mitori/idl/geometry.hpp"
#include "mitori/idl/traits.hpp"

namespace mitori::executor {

namespace {

using Clock = std::chrono::steady_clock;

contact::SubSkill from_idl(mitori_task_SubSkillKind k) {
  switch (k) {
    case mitori_task_SKILL_MAKE_CONTACT_TRANSLATION: return contact::SubSkill::kMakeContactTranslation;
    case mitori_task_SKILL_MAKE_CONTACT_ROTATION: return contact::SubSkill::kMakeContactRotation;
    case mitori_task_SKILL_SLIDE_TRANSLATION: return contact::SubSkill::kSlideTranslation;
    case mitori_task_SKILL_SLIDE_ROTATION: return contact::SubSkill::kSlideRotation;
    case mitori_task_SKILL_SINGULAR_MAINTAINING_TO_CONSTRAINING: return contact::SubSkill::kSingularMaintainingToConstraining;
    case mitori_task_SKILL_SINGULAR_DETACHING_TO_CONSTRAINING: return contact::SubSkill::kSingularDetachingToConstraining;
    case mitori_task_SKILL_SINGULAR_MAINTAINING_TO_DETACHING: return contact::SubSkill::kSingularMaintainingToDetaching;
    case mitori_task_SKILL_DETACH: return contact::SubSkill::kDetach;
    default: return contact::SubSkill::kNone;
  }
}

// A command from the network as the runner takes it, or why it cannot be run.
std::optional<std::string> to_command(const mitori_skill_SubSkillCommand& c, planner::SkillCommand& out) {
  out.kind = from_idl(c.kind);
  out.transition_index = c.transition_index;
  out.direction = idl::from_idl(c.direction);
  out.rotation_axis = idl::from_idl(c.rotation_axis);
  out.axis_point_m = idl::from_idl(c.axis_point_m);
  for (size_t i = 0; i < 6; ++i) {
    out.axes.force_controlled[i] = c.force_controlled[i];
    out.axes.desired_wrench[i] = c.desired_wrench[i];
  }
  out.speed_m_s = c.speed_m_s;
  out.end_force_n = c.end_force_n;
  out.end_drag_n = c.end_drag_n;
  out.timeout_s = c.timeout_s;
  out.expected_distance_m = c.expected_distance_m;
  out.end_distance_m = c.end_distance_m;
  if (c.has_target_position) out.target_position_m = idl::from_idl(c.target_position_m);
  if (c.has_target_orientation) {
    const auto& q = c.target_orientation;
    out.target_orientation = Eigen::Quaterniond(q.w, q.x, q.y, q.z);
  }
  const double numbers[] = {out.speed_m_s, out.end_force_n, out.end_drag_n, out.timeout_s, out.expected_distance_m,
                            out.end_distance_m};
  for (double v : numbers)
    if (!std::isfinite(v) || v < 0) return std::string("a speed, threshold, distance or timeout that is negative or not finite");
  for (double v : out.axes.desired_wrench)
    if (!std::isfinite(v)) return std::string("a desired wrench that is not finite");
  if (!out.direction.allFinite() || std::abs(out.direction.norm() - 1.0) > 1e-3)
    return std::string("a direction that is not a unit vector");
  if (!(out.speed_m_s > 0 && out.speed_m_s <= 0.1)) return std::string("a speed outside (0, 0.1] m/s");
  if (!(out.timeout_s > 0)) return std::string("no timeout");
  if (out.kind == contact::SubSkill::kMakeContactRotation || out.kind == contact::SubSkill::kSlideRotation)
    return std::string("a rotation sub-skill (not executed yet)");
  return std::nullopt;
}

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
  c.runner.period_s = c.period_ms * 1e-3;
  c.runner.max_force_n = m.number("max_force_n", c.runner.max_force_n, 1.0, 500.0);
  return c;
}

ExecutorNode::ExecutorNode(ExecutorConfig config)
    : config_(std::move(config)), hand_(config_.hand_id == 0 ? robot::HandModel::right() : robot::HandModel::left()) {
  // The hand points down at the object, which stands up (tools/execution's cell).
  tcp_T_object_ = Eigen::Translation3d(0, 0, config_.grasp_depth_m) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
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
    Pending p{c.command_id, {}};
    if (const auto why = to_command(c, p.command)) {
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
  const Eigen::Isometry3d world_T_tcp = Eigen::Translation3d(config_.world_p_arm_base_m) * idl::from_idl(arm_.base_T_tcp);
  m.task_T_tcp = config_.world_T_task.inverse() * world_T_tcp;
  if (have_hand_) {
    std::vector<robot::FingerJoints> q(hand_.fingers.size());
    std::vector<robot::Wrench> w(hand_.fingers.size());
    for (size_t i = 0; i < hand_.fingers.size(); ++i) {
      const auto& f = hand_sample_.fingers[i];
      for (size_t j = 0; j < robot::kFingerJoints; ++j) q[i][j] = f.joint_position_rad[j];
      w[i] << f.fingertip_wrench.force_n.x, f.fingertip_wrench.force_n.y, f.fingertip_wrench.force_n.z,
          f.fingertip_wrench.torque_nm.x, f.fingertip_wrench.torque_nm.y, f.fingertip_wrench.torque_nm.z;
    }
    const robot::Wrench on_fingers = robot::sum_fingertips(hand_, q, w);
    // The first reading, free: the grasped object's weight.
    if (!tared_) {
      tare_ = on_fingers;
      tared_ = true;
    }
    const robot::Wrench contact = on_fingers - tare_;
    const Eigen::Matrix3d R = m.task_T_tcp.linear();
    m.contact_wrench.head<3>() = R * contact.tail<3>();
    m.contact_wrench.tail<3>() = R * contact.head<3>();
  }
  return m;
}

void ExecutorNode::tick(std::chrono::steady_clock::time_point now) {
  const auto m = measure();
  if (!running_) {
    std::optional<Pending> next;
    {
      const std::lock_guard lock(mutex_);
      if (!queue_.empty()) {
        next = std::move(queue_.front());
        queue_.pop_front();
      }
    }
    if (!next) return;
    if (!m) {
      report(next->id, mitori_skill_SKILL_FAILED, "no arm state: is the arm service running?");
      ++failed_;
      return;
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
  setpoint_.base_T_tcp = idl::to_idl(base_T_tcp);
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
  return {!have_arm_, detail};
}

}  // namespace mitori::executor
