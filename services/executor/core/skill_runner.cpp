#include "mitori/executor/skill_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace mitori::executor {

std::string RunnerOptions::problem() const {
  if (!(period_s > 0 && period_s <= 0.1)) return "period_s must be in (0, 0.1]";
  if (!(force_gain_m_per_n > 0) || !(torque_compliance_rad_per_nm >= 0)) return "gains must be positive";
  if (!(max_step_m > 0) || !(max_compliance_rad >= 0)) return "step limits must be positive";
  if (!(max_force_n > 0)) return "max_force_n must be positive";
  if (confirm_cycles < 1) return "confirm_cycles must be at least 1";
  return {};
}

SkillRunner::SkillRunner(planner::SkillCommand command, RunnerOptions options, const Eigen::Isometry3d& tcp_T_object)
    : command_(std::move(command)), options_(options) {
  if (const auto p = options_.problem(); !p.empty()) throw std::invalid_argument("skill runner: " + p);
  if (command_.target_orientation)
    target_tcp_rotation_ = command_.target_orientation->toRotationMatrix() * tcp_T_object.linear().transpose();
  tcp_p_control_ = tcp_T_object.translation();
}

void SkillRunner::start(const Measurement& m) { setpoint_ = m.task_T_tcp * Eigen::Translation3d(tcp_p_control_); }

bool SkillRunner::confirmed(bool condition, int& counter) const {
  counter = condition ? counter + 1 : 0;
  return counter >= options_.confirm_cycles;
}

Outcome SkillRunner::fail(std::string why) {
  reason_ = std::move(why);
  return Outcome::kFailed;
}

CycleOutput SkillRunner::cycle(const Measurement& m) {
  CycleOutput out;
  ++cycles_;
  const auto& axes = command_.axes;
  // The wrench at the compliance centre: the same force, its torque about that point.
  Vector6 f = m.contact_wrench;
  const Eigen::Vector3d lever = m.task_T_tcp.linear() * tcp_p_control_;
  f.head<3>() -= lever.cross(Eigen::Vector3d(f.tail<3>()));
  const double force = f.tail<3>().norm();
  peak_force_n_ = std::max(peak_force_n_, force);
  char buf[160];

  // ---- end conditions and errors, on what the sensors say now ----
  if (confirmed(force > options_.max_force_n, over_count_)) {
    std::snprintf(buf, sizeof buf, "contact force %.1f N above the %.1f N limit", force, options_.max_force_n);
    out.outcome = fail(buf);
  }
  const double counter_force = -f.tail<3>().dot(command_.direction);
  // Early: not yet half of the demonstrated travel, so a counter-force is not the contact aimed at.
  const bool early = travelled_m_ < 0.5 * command_.expected_distance_m;
  // The pressed axes: force-controlled translation with a desired force.
  double pressed = 0, wanted = 0;
  for (int k = 3; k < 6; ++k) {
    const double d = axes.desired_wrench[static_cast<size_t>(k)];
    if (!axes.force_controlled[static_cast<size_t>(k)] || d == 0.0) continue;
    pressed += f[k] * (d > 0 ? 1.0 : -1.0);
    wanted += std::abs(d);
  }
  // The press counts as made once it has held near its force for a while: a slide that starts
  // with the spring still loaded from the make-contact must not take the first swing for its end.
  if (wanted > 0 && !pressed_established_ &&
      confirmed(std::abs(pressed - wanted) <= 0.3 * wanted, settle_count_) && settle_count_ >= 4 * options_.confirm_cycles)
    pressed_established_ = true;
  if (out.outcome == Outcome::kRunning) {
    // A make-contact ends on a contact it made: one it started in (the spring still loaded by
    // the sub-skill before) must first let go below the threshold.
    if (counter_force < 0.5 * command_.end_force_n) free_of_start_contact_ = true;
    if (command_.end_force_n > 0 && free_of_start_contact_ && !early &&
        confirmed(counter_force >= command_.end_force_n, end_count_)) {
      std::snprintf(buf, sizeof buf, "counter-force %.1f N after %.1f mm", counter_force, travelled_m_ * 1e3);
      reason_ = buf;
      out.outcome = Outcome::kSucceeded;
    } else if (command_.end_force_n > 0 && early && confirmed(counter_force >= options_.early_contact_n, end_count_)) {
      // Pressed this hard this early, it found no way around what it met (5.7).
      std::snprintf(buf, sizeof buf, "unexpected contact: counter-force %.1f N after %.1f mm of a demonstrated %.1f mm",
                    counter_force, travelled_m_ * 1e3, command_.expected_distance_m * 1e3);
      out.outcome = fail(buf);
    } else if (command_.target_position_m && at_target_) {
      std::snprintf(buf, sizeof buf, "at the demonstrated end, %.1f mm along", travelled_m_ * 1e3);
      reason_ = buf;
      out.outcome = Outcome::kSucceeded;
    } else if (!command_.target_position_m && command_.end_distance_m > 0 && travelled_m_ >= command_.end_distance_m) {
      std::snprintf(buf, sizeof buf, "at the demonstrated end, %.1f mm", travelled_m_ * 1e3);
      reason_ = buf;
      out.outcome = Outcome::kSucceeded;
    } else if (command_.end_drag_n > 0 && !command_.target_position_m && pressed_established_ &&
               confirmed(pressed < command_.end_drag_n, end_count_)) {
      std::snprintf(buf, sizeof buf, "normal drag %.1f N after %.1f mm", pressed, travelled_m_ * 1e3);
      reason_ = buf;
      out.outcome = Outcome::kSucceeded;
    } else if (command_.end_drag_n > 0 && !command_.target_position_m && pressed_established_ &&
               pressed_in_m_ > options_.slide_drop_m) {
      std::snprintf(buf, sizeof buf, "the pressed contact gave way %.1f mm after %.1f mm", pressed_in_m_ * 1e3,
                    travelled_m_ * 1e3);
      reason_ = buf;
      out.outcome = Outcome::kSucceeded;
    } else if (command_.kind == contact::SubSkill::kDetach && confirmed(force < options_.detach_force_n, end_count_)) {
      std::snprintf(buf, sizeof buf, "contact left after %.1f mm", travelled_m_ * 1e3);
      reason_ = buf;
      out.outcome = Outcome::kSucceeded;
    } else if (command_.end_drag_n == 0 && wanted > 0 && pressed_established_ &&
               confirmed(pressed < options_.lost_fraction * wanted, lost_count_)) {
      std::snprintf(buf, sizeof buf, "pressed contact lost: %.1f N where %.1f N is pressed", pressed, wanted);
      out.outcome = fail(buf);
    } else if (command_.end_drag_n > 0 && confirmed(counter_force > options_.against_slide_n, against_count_)) {
      std::snprintf(buf, sizeof buf, "unexpected contact: %.1f N against the slide after %.1f mm", counter_force,
                    travelled_m_ * 1e3);
      out.outcome = fail(buf);
    } else if (elapsed_s() > command_.timeout_s) {
      std::snprintf(buf, sizeof buf, "timeout after %.1f s, %.1f mm along the direction", elapsed_s(),
                    travelled_m_ * 1e3);
      out.outcome = fail(buf);
    }
  }
  const Eigen::Translation3d control_T_tcp(-tcp_p_control_);
  if (out.outcome != Outcome::kRunning) {
    out.task_T_tcp_setpoint = setpoint_ * control_T_tcp;
    out.travelled_m = travelled_m_;
    return out;
  }

  // ---- eq. 5.2: the ideal step on position axes, K (f - f_d) on force axes ----
  // A make-contact presses no harder than press_limit_n: past that it waits (while the
  // force-controlled axes and the centring find the way) rather than push the peg through.
  const double guard = command_.end_force_n > 0 ? std::clamp(1.0 - counter_force / options_.press_limit_n, 0.0, 1.0) : 1.0;
  const double ideal = command_.speed_m_s * options_.period_s * guard;
  Eigen::Vector3d dp, compliance;
  for (int k = 0; k < 3; ++k) {
    const auto r = static_cast<size_t>(k), t = static_cast<size_t>(k + 3);
    dp[k] = axes.force_controlled[t] ? options_.force_gain_m_per_n * (f[k + 3] - axes.desired_wrench[t])
                                     : command_.direction[k] * ideal;
    compliance[k] = axes.force_controlled[r] ? options_.torque_compliance_rad_per_nm * (f[k] - axes.desired_wrench[r]) : 0.0;
  }
  // Centring: a peg pressed into a hole it is beside rests on the rim on one side, and the torque
  // of that support about the peg's bottom centre points the way out; the force-controlled
  // sideways axes move away from it, so the peg slides over the hole and drops in.
  // Only while it rests there (held up early in its travel): once it is in, the walls guide it
  // and their torques would only rock it; at the bottom it is done.
  const bool held_up = counter_force >= 0.3 * options_.press_limit_n && early;
  if (options_.centring_gain_m_per_nm > 0 && command_.end_force_n > 0 && held_up) {
    const Eigen::Vector3d towards = options_.centring_gain_m_per_nm * f.head<3>().cross(-command_.direction);
    for (int k = 0; k < 3; ++k)
      if (axes.force_controlled[static_cast<size_t>(k + 3)] && axes.desired_wrench[static_cast<size_t>(k + 3)] == 0.0)
        dp[k] += towards[k];
  }
  if (command_.target_position_m) {
    // Toward the demonstrated end on the position-controlled axes, at the command's speed.
    Eigen::Vector3d to_go = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (!axes.force_controlled[static_cast<size_t>(k + 3)]) to_go[k] = (*command_.target_position_m)[k] - setpoint_.translation()[k];
    const double step = std::min(ideal, to_go.norm());
    for (int k = 0; k < 3; ++k)
      if (!axes.force_controlled[static_cast<size_t>(k + 3)]) dp[k] = to_go.norm() > 0 ? to_go[k] / to_go.norm() * step : 0.0;
    at_target_ = to_go.norm() < 1e-5;
  }
  if (dp.norm() > options_.max_step_m) dp *= options_.max_step_m / dp.norm();
  if (compliance.norm() > options_.max_compliance_rad) compliance *= options_.max_compliance_rad / compliance.norm();
  travelled_m_ += ideal;
  setpoint_.translation() += dp;
  // Into the contact is against the free direction: the way the desired force is not.
  if (pressed_established_)
    for (int k = 3; k < 6; ++k) {
      const double d = axes.desired_wrench[static_cast<size_t>(k)];
      if (axes.force_controlled[static_cast<size_t>(k)] && d != 0.0) pressed_in_m_ -= dp[k - 3] * (d > 0 ? 1.0 : -1.0);
    }
  // The ideal orientation turns toward the target on the position-controlled rotation axes.
  if (target_tcp_rotation_) {
    const Eigen::AngleAxisd to_target(*target_tcp_rotation_ * setpoint_.linear().transpose());
    const Eigen::Vector3d e = to_target.axis() * to_target.angle();
    const double most = options_.turn_rate_rad_s * options_.period_s;
    Eigen::Vector3d dr = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (!axes.force_controlled[static_cast<size_t>(k)]) dr[k] = std::clamp(e[k], -most, most);
    if (dr.norm() > 0) setpoint_.linear() = Eigen::AngleAxisd(dr.norm(), dr.normalized()).toRotationMatrix() * setpoint_.linear();
  }
  Eigen::Isometry3d control = setpoint_;
  if (compliance.norm() > 0)
    control.linear() = Eigen::AngleAxisd(compliance.norm(), compliance.normalized()).toRotationMatrix() * setpoint_.linear();
  out.task_T_tcp_setpoint = control * control_T_tcp;
  out.travelled_m = travelled_m_;
  return out;
}

}  // namespace mitori::executor
