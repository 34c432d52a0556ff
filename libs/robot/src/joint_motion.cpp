#include "mitori/robot/joint_motion.hpp"

#include <algorithm>
#include <cmath>

namespace mitori::robot {

SingleJointStep step_joint(const JointRange& range, double q_now, double v_now, double target, double dt) {
  SingleJointStep s;
  const double error = target - q_now;
  const double a = range.acceleration_rad_s2;
  const double exact = error / dt;
  // The fastest speed from which the joint can still stop at the target.
  const double stoppable = std::sqrt(2.0 * a * std::abs(error));
  double v = std::copysign(std::min({std::abs(exact), range.velocity_rad_s, stoppable}), error);
  if (std::abs(exact) > range.velocity_rad_s) s.limited |= kVelocityLimited;
  const double dv = std::clamp(v - v_now, -a * dt, a * dt);
  if (dv != v - v_now) s.limited |= kAccelerationLimited;
  v = v_now + dv;
  double q = q_now + v * dt;
  if (q <= range.lower_rad || q >= range.upper_rad) {
    q = std::clamp(q, range.lower_rad, range.upper_rad);
    v = (q - q_now) / dt;
    s.limited |= kAtPositionLimit;
  }
  s.q_rad = q;
  s.v_rad_s = v;
  return s;
}

LimitedStep step_toward(const JointLimits& limits, const JointMotion& now, const Joints& target, double dt) {
  LimitedStep s;
  for (int i = 0; i < kJoints; ++i) {
    const JointRange range{limits.lower_rad[i], limits.upper_rad[i], limits.velocity_rad_s[i],
                           limits.acceleration_rad_s2[i]};
    const SingleJointStep j = step_joint(range, now.q_rad[i], now.v_rad_s[i], target[i], dt);
    s.next.q_rad[i] = j.q_rad;
    s.next.v_rad_s[i] = j.v_rad_s;
    s.limited |= j.limited;
  }
  return s;
}

}  // namespace mitori::robot
