#include "mitori/robot/joint_motion.hpp"

#include <algorithm>
#include <cmath>

namespace mitori::robot {

LimitedStep step_toward(const JointLimits& limits, const JointMotion& now, const Joints& target, double dt) {
  LimitedStep s;
  for (int i = 0; i < kJoints; ++i) {
    const double error = target[i] - now.q_rad[i];
    const double a = limits.acceleration_rad_s2[i];
    const double exact = error / dt;
    // The fastest speed from which the joint can still stop at the target.
    const double stoppable = std::sqrt(2.0 * a * std::abs(error));
    double v = std::copysign(std::min({std::abs(exact), limits.velocity_rad_s[i], stoppable}), error);
    if (std::abs(exact) > limits.velocity_rad_s[i]) s.limited |= kVelocityLimited;
    const double dv = std::clamp(v - now.v_rad_s[i], -a * dt, a * dt);
    if (dv != v - now.v_rad_s[i]) s.limited |= kAccelerationLimited;
    v = now.v_rad_s[i] + dv;
    double q = now.q_rad[i] + v * dt;
    if (q <= limits.lower_rad[i] || q >= limits.upper_rad[i]) {
      q = std::clamp(q, limits.lower_rad[i], limits.upper_rad[i]);
      v = (q - now.q_rad[i]) / dt;
      s.limited |= kAtPositionLimit;
    }
    s.next.q_rad[i] = q;
    s.next.v_rad_s[i] = v;
  }
  return s;
}

}  // namespace mitori::robot
