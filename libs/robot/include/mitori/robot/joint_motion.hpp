// One control cycle of joint motion toward a target within the arm's velocity, acceleration and
// position limits. Pure: Eigen only.
#pragma once

#include <cstdint>

#include "mitori/robot/arm_model.hpp"

namespace mitori::robot {

struct JointMotion {
  Joints q_rad = Joints::Zero();
  Joints v_rad_s = Joints::Zero();
};

// Which limits shaped a step (the bits match the IDL's LIMIT_JOINT_* flags).
enum LimitBits : uint32_t {
  kAtPositionLimit = 0x01,
  kVelocityLimited = 0x02,
  kAccelerationLimited = 0x04,
};

struct LimitedStep {
  JointMotion next;
  uint32_t limited = 0;  // LimitBits
};

struct JointRange {
  double lower_rad, upper_rad, velocity_rad_s, acceleration_rad_s2;
};
struct SingleJointStep {
  double q_rad = 0, v_rad_s = 0;
  uint32_t limited = 0;  // LimitBits
};
// One joint's step toward `target_rad`, as step_toward below (the hand's fingers use it too).
SingleJointStep step_joint(const JointRange& range, double q_rad, double v_rad_s, double target_rad, double dt_s);

// Moves each joint toward `target_rad` over `dt_s`: exactly there when the limits allow it,
// otherwise as fast as its velocity limit allows while it can still stop at the target with its
// acceleration limit, its velocity changing by at most that limit; never past a position limit.
LimitedStep step_toward(const JointLimits& limits, const JointMotion& now, const Joints& target_rad, double dt_s);

}  // namespace mitori::robot
