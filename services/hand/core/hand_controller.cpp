#include "mitori/hand/hand_controller.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mitori/robot/joint_motion.hpp"

namespace mitori::hand {

HandController::HandController(robot::HandModel model, robot::SetpointTiming timing)
    : model_(std::move(model)), guard_(timing) {
  if (model_.fingers.empty() || model_.fingers.size() > kMaxFingers)
    throw std::invalid_argument("hand " + model_.name + ": 1 to 5 fingers");
  if (const auto p = timing.problem(); !p.empty()) throw std::invalid_argument("setpoint timing: " + p);
}

void HandController::start(const FingerArray& measured) {
  command_ = measured;
  target_ = measured;
  velocity_ = {};
}

robot::Rejection HandController::check(const Setpoint& s, int64_t now_ns, std::string& why) const {
  using robot::Rejection;
  if (const Rejection r = guard_.check_timing(s.stamp_ns, s.valid_until_ns, now_ns, why); r != Rejection::kNone)
    return r;
  char buf[160];
  switch (s.mode) {
    case Mode::kHold:
    case Mode::kRelease: return Rejection::kNone;
    case Mode::kGrasp:
      if (!std::isfinite(s.grasp_force_n)) {
        why = "grasp force is not finite";
        return Rejection::kNonFinite;
      }
      if (s.grasp_force_n <= 0 || s.grasp_force_n > model_.max_grasp_force_n) {
        std::snprintf(buf, sizeof buf, "grasp force %.3f N outside (0, %.1f]", s.grasp_force_n,
                      model_.max_grasp_force_n);
        why = buf;
        return Rejection::kOutOfLimits;
      }
      return Rejection::kNone;
    case Mode::kPosition:
      if (s.finger_count != fingers()) {
        std::snprintf(buf, sizeof buf, "%u fingers commanded, the hand has %zu", s.finger_count, fingers());
        why = buf;
        return Rejection::kOutOfLimits;
      }
      for (size_t i = 0; i < fingers(); ++i)
        for (size_t j = 0; j < robot::kFingerJoints; ++j) {
          const double q = s.q_rad[i][j];
          if (std::isfinite(q) && q >= model_.lower_rad && q <= model_.upper_rad) continue;
          std::snprintf(buf, sizeof buf, "finger %zu joint %zu: %.4f rad %s [%.3f, %.3f]", i + 1, j + 1, q,
                        std::isfinite(q) ? "outside" : "is not finite, range", model_.lower_rad, model_.upper_rad);
          why = buf;
          return std::isfinite(q) ? Rejection::kOutOfLimits : Rejection::kNonFinite;
        }
      return Rejection::kNone;
    case Mode::kUnknown: break;
  }
  why = "mode is not hold, position, grasp or release";
  return Rejection::kUnknownMode;
}

CycleResult HandController::cycle(const Setpoint* received, int64_t now_ns,
                                  const std::array<bool, kMaxFingers>& touching, std::string& why) {
  CycleResult r;
  if (received != nullptr) {
    r.rejection = check(*received, now_ns, why);
    if (r.rejection == robot::Rejection::kNone) {
      guard_.accept(received->stamp_ns);
      mode_ = received->mode;
      following_seq_ = received->seq;
      grasp_force_n_ = mode_ == Mode::kGrasp ? received->grasp_force_n : 0.0;
      for (size_t i = 0; i < fingers(); ++i) {
        switch (mode_) {
          case Mode::kPosition: target_[i] = received->q_rad[i]; break;
          case Mode::kGrasp: target_[i] = model_.closed_rad; break;
          case Mode::kRelease: target_[i] = model_.open_rad; break;
          default: target_[i] = command_[i]; break;
        }
      }
      sticky_flags_ = 0;
      r.accepted = true;
    } else {
      guard_.reject(r.rejection);
      sticky_flags_ = kFlagRejected;
    }
  }
  const bool holding = guard_.end_cycle();
  const double dt = static_cast<double>(guard_.timing().period_ns) * 1e-9;
  const robot::JointRange range{model_.lower_rad, model_.upper_rad, model_.velocity_rad_s, model_.acceleration_rad_s2};
  for (size_t i = 0; i < fingers(); ++i) {
    // A grasping finger that touches stays: the grasp force, not the position, holds the part.
    const bool stay = holding || mode_ == Mode::kHold || (mode_ == Mode::kGrasp && touching[i]);
    for (size_t j = 0; j < robot::kFingerJoints; ++j) {
      if (stay) {
        velocity_[i][j] = 0;
        continue;
      }
      const robot::SingleJointStep s = robot::step_joint(range, command_[i][j], velocity_[i][j], target_[i][j], dt);
      command_[i][j] = s.q_rad;
      velocity_[i][j] = s.v_rad_s;
      r.flags |= s.limited & (kFlagAtPositionLimit | kFlagVelocityLimited);
    }
  }
  r.mode = holding ? Mode::kHold : mode_;
  r.grasp_force_n = grasp_force_n_;  // a hold keeps squeezing: the part stays in the hand
  if (holding) r.flags |= kFlagHolding;
  r.flags |= sticky_flags_;
  r.command = command_;
  return r;
}

}  // namespace mitori::hand
