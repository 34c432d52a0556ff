#include "mitori/executor/skill_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mitori/skill/kinds.hpp"

namespace mitori::executor {

std::string RunnerOptions::problem() const {
  if (!(period_s > 0 && period_s <= 0.1)) return "period_s must be in (0, 0.1]";
  if (!(force_gain_m_per_n > 0) || !(torque_compliance_rad_per_nm >= 0)) return "gains must be positive";
  if (!(max_step_m > 0) || !(max_compliance_rad >= 0)) return "step limits must be positive";
  if (!(max_force_n > 0)) return "max_force_n must be positive";
  if (confirm_cycles < 1) return "confirm_cycles must be at least 1";
  return {};
}

SkillRunner::SkillRunner(skill::SkillCommand command, RunnerOptions options, const Eigen::Isometry3d& tcp_T_object)
    : command_(std::move(command)),
      options_(options),
      monitor_(command_.ends, command_.failures, std::max(options.confirm_cycles, 1)) {
  if (const auto p = options_.problem(); !p.empty()) throw std::invalid_argument("skill runner: " + p);
  if (command_.target_orientation)
    target_tcp_rotation_ = command_.target_orientation->toRotationMatrix() * tcp_T_object.linear().transpose();
  tcp_p_control_ = tcp_T_object.translation();
  for (const auto& e : command_.ends)
    if (const auto* at = std::get_if<skill::AtTarget>(&e)) target_tolerance_m_ = at->tolerance_m;
  drops_at_target_ = skill::definition(command_.kind).drops_at_target && command_.target_position_m;
  turns_ = command_.turns();
  press_reaction_ = command_.axes.pressed_signs();
  if (press_reaction_.norm() > 0) press_reaction_.normalize();
}

void SkillRunner::start(const Measurement& m) {
  setpoint_ = m.task_T_tcp * Eigen::Translation3d(tcp_p_control_);
  if (command_.target_position_m) start_to_target_m_ = (*command_.target_position_m - setpoint_.translation()).norm();
  to_target_m_ = start_to_target_m_;
}

double SkillRunner::progress() const {
  if (command_.target_position_m)
    return start_to_target_m_ > 0 ? std::clamp(1.0 - to_target_m_ / start_to_target_m_, 0.0, 1.0) : 1.0;
  if (command_.expected_distance_m > 0) return std::clamp(travelled_m_ / command_.expected_distance_m, 0.0, 1.0);
  return 0.0;
}

Outcome SkillRunner::fail(std::string why) {
  reason_ = std::move(why);
  return Outcome::kFailed;
}

void SkillRunner::search_for_the_drop(const spatial::Wrench& f, double pressed_n, double wanted_n) {
  const auto& force_axis = command_.axes.force_controlled.translation;
  // Once the press starts to give way short of the target (the hole nearer than believed), the
  // slide stops there: pushed on, the peg would jam against the far wall of the mouth.
  if (!dropped_short_ && !at_target_ && pressed_in_m_ > kDropStartedM) {
    dropped_short_ = true;
    for (int k = 0; k < 3; ++k)
      if (!force_axis[static_cast<size_t>(k)])
        search_offset_m_[k] = setpoint_.translation()[k] - (*command_.target_position_m)[k];
  }
  // At the target the peg rests on the rim's strip wherever the hole is not quite where it was
  // believed; the torque of that support about the peg's bottom centre points the way to the
  // mouth, as for a make-contact held up on the rim (cycle): the target moves that way, across
  // the press, and the position axes follow it at the command's speed. Once in the mouth the
  // press no longer rests on anything and the search stops.
  if (!(at_target_ || dropped_short_) || !pressed_established_ || pressed_n < 0.5 * wanted_n) return;
  const Eigen::Vector3d towards = options_.centring_gain_m_per_nm * f.torque_nm.cross(press_reaction_);
  for (int k = 0; k < 3; ++k)
    if (!force_axis[static_cast<size_t>(k)]) search_offset_m_[k] += towards[k];
}

CycleOutput SkillRunner::cycle(const Measurement& m) {
  CycleOutput out;
  ++cycles_;
  const auto& axes = command_.axes;
  // The wrench at the compliance centre: the same force, its torque about that point.
  const Eigen::Vector3d lever = m.task_T_tcp.linear() * tcp_p_control_;
  const spatial::Wrench f = m.contact_wrench.about(lever);
  const double force = f.force_n.norm();
  peak_force_n_ = std::max(peak_force_n_, force);

  // ---- the executor's safety, then the command's end and failure conditions ----
  const bool over = skill::confirmed(force > options_.max_force_n, over_count_, options_.confirm_cycles);
  const double counter_force = -f.force_n.dot(command_.direction);
  // A turn's counter-torque: about its axis, against the turn (the torque shifted from the
  // compliance centre to the axis point).
  double counter_torque = 0;
  if (turns_) {
    const Eigen::Vector3d centre = m.task_T_tcp * tcp_p_control_;
    const Eigen::Vector3d about_axis = f.torque_nm + (centre - command_.axis_point_m).cross(f.force_n);
    counter_torque = -about_axis.dot(command_.rotation_axis);
  }
  // Early: not yet half of the demonstrated travel, so a counter-force is not the contact aimed at.
  const bool early = travelled_m_ < 0.5 * command_.expected_distance_m;
  const double pressed = axes.pressed_n(f), wanted = axes.wanted_n();
  // The press counts as made once it has held near its force for a while: a slide that starts
  // with the spring still loaded from the make-contact must not take the first swing for its end.
  if (wanted > 0 && !pressed_established_ &&
      skill::confirmed(std::abs(pressed - wanted) <= 0.3 * wanted, settle_count_, options_.confirm_cycles) &&
      settle_count_ >= 4 * options_.confirm_cycles)
    pressed_established_ = true;
  const skill::Reading reading{.force_n = force,
                               .counter_force_n = counter_force,
                               .counter_torque_nm = counter_torque,
                               .pressed_n = pressed,
                               .wanted_n = wanted,
                               .pressed_established = pressed_established_,
                               .early = early,
                               .at_target = at_target_,
                               .travelled_m = travelled_m_,
                               .pressed_in_m = pressed_in_m_,
                               .expected_distance_m = command_.expected_distance_m};
  std::string why;
  const skill::Verdict verdict = monitor_.check(reading, why);
  if (over) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "contact force %.1f N above the %.1f N limit", force, options_.max_force_n);
    out.outcome = fail(buf);
  } else if (verdict == skill::Verdict::kSucceeded) {
    reason_ = std::move(why);
    out.outcome = Outcome::kSucceeded;
  } else if (verdict == skill::Verdict::kFailed) {
    out.outcome = fail(std::move(why));
  } else if (elapsed_s() > command_.timeout_s) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "timeout after %.1f s, %.1f mm along the direction", elapsed_s(),
                  travelled_m_ * 1e3);
    out.outcome = fail(buf);
  }
  const Eigen::Translation3d control_T_tcp(-tcp_p_control_);
  if (out.outcome != Outcome::kRunning) {
    out.task_T_tcp_setpoint = setpoint_ * control_T_tcp;
    out.travelled_m = travelled_m_;
    out.progress = out.outcome == Outcome::kSucceeded ? 1.0 : progress();
    return out;
  }

  // ---- eq. 5.2: the ideal step on position axes, K (f - f_d) on force axes ----
  // A make-contact presses no harder than press_limit_n: past that it waits (while the
  // force-controlled axes and the centring find the way) rather than push the peg through.
  const bool presses = command_.presses_into_contact();
  const double guard = presses ? std::clamp(1.0 - counter_force / options_.press_limit_n, 0.0, 1.0) : 1.0;
  const double ideal = command_.speed_m_s * options_.period_s * guard;
  const auto& force_axis = axes.force_controlled.translation;
  const auto& torque_axis = axes.force_controlled.rotation;
  Eigen::Vector3d dp, compliance;
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<size_t>(k);
    dp[k] = force_axis[i] ? options_.force_gain_m_per_n * (f.force_n[k] - axes.desired.force_n[k])
                          : command_.direction[k] * ideal;
    compliance[k] =
        torque_axis[i] ? options_.torque_compliance_rad_per_nm * (f.torque_nm[k] - axes.desired.torque_nm[k]) : 0.0;
  }
  // Centring: a peg pressed into a hole it is beside rests on the rim on one side, and the torque
  // of that support about the peg's bottom centre points the way out; the force-controlled
  // sideways axes move away from it, so the peg slides over the hole and drops in.
  // Only while it rests there (held up early in its travel): once it is in, the walls guide it
  // and their torques would only rock it; at the bottom it is done.
  const bool held_up = counter_force >= 0.3 * options_.press_limit_n && early;
  if (options_.centring_gain_m_per_nm > 0 && presses && held_up) {
    const Eigen::Vector3d towards = options_.centring_gain_m_per_nm * f.torque_nm.cross(-command_.direction);
    for (int k = 0; k < 3; ++k)
      if (force_axis[static_cast<size_t>(k)] && axes.desired.force_n[k] == 0.0) dp[k] += towards[k];
  }
  if (drops_at_target_) search_for_the_drop(f, pressed, wanted);
  if (command_.target_position_m) {
    // Toward the demonstrated end on the position-controlled axes, at the command's speed.
    const Eigen::Vector3d target = *command_.target_position_m + search_offset_m_;
    Eigen::Vector3d to_go = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (!force_axis[static_cast<size_t>(k)]) to_go[k] = target[k] - setpoint_.translation()[k];
    const double step = std::min(ideal, to_go.norm());
    for (int k = 0; k < 3; ++k)
      if (!force_axis[static_cast<size_t>(k)]) dp[k] = to_go.norm() > 0 ? to_go[k] / to_go.norm() * step : 0.0;
    to_target_m_ = to_go.norm();
    at_target_ = to_go.norm() < target_tolerance_m_;
  }
  if (dp.norm() > options_.max_step_m) dp *= options_.max_step_m / dp.norm();
  if (compliance.norm() > options_.max_compliance_rad) compliance *= options_.max_compliance_rad / compliance.norm();
  travelled_m_ += ideal;
  if (turns_) {
    // The ideal trajectory of a turn: the whole setpoint about the axis through its point, at the
    // command's rate (`ideal` is in radians); the force-controlled axes add their term after.
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(ideal, command_.rotation_axis).toRotationMatrix();
    const Eigen::Vector3d& p = command_.axis_point_m;
    setpoint_.translation() = p + turn * (setpoint_.translation() - p);
    setpoint_.linear() = turn * setpoint_.linear();
  }
  setpoint_.translation() += dp;
  // Into the contact is against the free direction: the way the desired force is not.
  if (pressed_established_) pressed_in_m_ -= axes.along_pressed(dp);
  // The ideal orientation turns toward the target on the position-controlled rotation axes.
  if (target_tcp_rotation_ && !turns_) {
    const Eigen::AngleAxisd to_target(*target_tcp_rotation_ * setpoint_.linear().transpose());
    const Eigen::Vector3d e = to_target.axis() * to_target.angle();
    const double most = options_.turn_rate_rad_s * options_.period_s;
    Eigen::Vector3d dr = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (!torque_axis[static_cast<size_t>(k)]) dr[k] = std::clamp(e[k], -most, most);
    if (dr.norm() > 0)
      setpoint_.linear() = Eigen::AngleAxisd(dr.norm(), dr.normalized()).toRotationMatrix() * setpoint_.linear();
  }
  Eigen::Isometry3d control = setpoint_;
  if (compliance.norm() > 0)
    control.linear() =
        Eigen::AngleAxisd(compliance.norm(), compliance.normalized()).toRotationMatrix() * setpoint_.linear();
  out.task_T_tcp_setpoint = control * control_T_tcp;
  out.travelled_m = travelled_m_;
  out.progress = progress();
  return out;
}

}  // namespace mitori::executor
