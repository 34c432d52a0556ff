#include "mitori/arm/arm_controller.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mitori::arm {

namespace {

std::string joint_value(int joint, double value_rad, const char* what) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "joint %d: %.4f rad %s", joint + 1, value_rad, what);
  return buf;
}

}  // namespace

ArmController::ArmController(robot::ArmModel model, robot::SetpointTiming timing, robot::IkOptions ik)
    : model_(std::move(model)), guard_(timing), ik_(ik) {
  if (const auto p = model_.problem(); !p.empty()) throw std::invalid_argument("arm model " + model_.name + ": " + p);
  if (const auto p = timing.problem(); !p.empty()) throw std::invalid_argument("setpoint timing: " + p);
}

void ArmController::start(const robot::JointMotion& measured) {
  command_.q_rad = measured.q_rad;
  command_.v_rad_s.setZero();
  target_rad_ = measured.q_rad;
}

robot::Rejection ArmController::check(const Setpoint& s, int64_t now_ns, std::string& why, robot::Joints& target) {
  using robot::Rejection;
  if (const Rejection r = guard_.check_timing(s.stamp_ns, s.valid_until_ns, now_ns, why); r != Rejection::kNone)
    return r;
  switch (s.mode) {
    case Mode::kHold: target = command_.q_rad; return Rejection::kNone;
    case Mode::kJointPosition:
      for (int i = 0; i < robot::kJoints; ++i) {
        const double q = s.q_rad[i];
        if (!std::isfinite(q)) {
          why = joint_value(i, q, "is not finite");
          return Rejection::kNonFinite;
        }
        if (q < model_.limits.lower_rad[i] || q > model_.limits.upper_rad[i]) {
          char range[64];
          std::snprintf(range, sizeof range, "outside [%.4f, %.4f]", model_.limits.lower_rad[i],
                        model_.limits.upper_rad[i]);
          why = joint_value(i, q, range);
          return Rejection::kOutOfLimits;
        }
      }
      target = s.q_rad;
      return Rejection::kNone;
    case Mode::kCartesianPose: {
      if (!s.base_p_tcp_m.allFinite() || !s.base_q_tcp_wxyz.allFinite()) {
        why = "the Cartesian pose is not finite";
        return Rejection::kNonFinite;
      }
      if (std::abs(s.base_q_tcp_wxyz.norm() - 1.0) > 1e-3) {
        why = "the orientation quaternion has length " + std::to_string(s.base_q_tcp_wxyz.norm()) + ", not 1";
        return Rejection::kNonFinite;
      }
      const Eigen::Vector3d& p = s.base_p_tcp_m;
      if (!model_.in_workspace(p)) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "tool at (%.4f, %.4f, %.4f) m: %.4f m from the shoulder (reach %.3f), floor %.3f", p.x(), p.y(),
                      p.z(), (p - model_.shoulder_m()).norm(), model_.workspace.reach_m, model_.workspace.floor_z_m);
        why = buf;
        return Rejection::kOutOfWorkspace;
      }
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      const auto& w = s.base_q_tcp_wxyz;
      pose.linear() = Eigen::Quaterniond(w[0], w[1], w[2], w[3]).normalized().toRotationMatrix();
      pose.translation() = p;
      // From the posture being commanded, so the solution is the nearby one.
      const robot::IkResult ik = robot::inverse(model_, pose, command_.q_rad, ik_);
      if (!ik.converged) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "no joint solution within the limits for the tool at (%.4f, %.4f, %.4f) m: "
                      "%.2e m, %.2e rad off after %d iterations",
                      p.x(), p.y(), p.z(), ik.position_error_m, ik.rotation_error_rad, ik.iterations);
        why = buf;
        return Rejection::kOutOfWorkspace;
      }
      target = ik.q_rad;
      return Rejection::kNone;
    }
    case Mode::kUnknown: break;
  }
  why = "mode is not hold, joint position or Cartesian pose";
  return Rejection::kUnknownMode;
}

CycleResult ArmController::cycle(const Setpoint* received, int64_t now_ns, std::string& why) {
  CycleResult r;
  if (received != nullptr) {
    robot::Joints target;
    r.rejection = check(*received, now_ns, why, target);
    if (r.rejection == robot::Rejection::kNone) {
      guard_.accept(received->stamp_ns);
      target_rad_ = target;
      following_seq_ = received->seq;
      following_mode_ = received->mode;
      sticky_flags_ = 0;
      r.accepted = true;
    } else {
      guard_.reject(r.rejection);
      sticky_flags_ = kFlagRejected | (r.rejection == robot::Rejection::kOutOfWorkspace ? kFlagOutOfWorkspace : 0u);
    }
  }
  const double dt = static_cast<double>(guard_.timing().period_ns) * 1e-9;
  if (guard_.end_cycle() || following_mode_ == Mode::kHold) {
    command_.v_rad_s.setZero();
    target_rad_ = command_.q_rad;
    r.mode = Mode::kHold;
    if (guard_.holding()) r.flags |= kFlagHolding;
  } else {
    const robot::LimitedStep step = robot::step_toward(model_.limits, command_, target_rad_, dt);
    command_ = step.next;
    r.flags |= step.limited;
    r.mode = following_mode_;
  }
  r.flags |= sticky_flags_;
  r.command = command_;
  return r;
}

}  // namespace mitori::arm
