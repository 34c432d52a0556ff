#include "mitori/bridge/control.hpp"

#include "mitori/bridge/geometry.hpp"
#include "enum_table.hpp"

namespace mitori::bridge {

namespace {

// The geometry conversions beside this file's own overloads, which would hide them.
using bridge::from_idl;
using bridge::to_idl;

// The safety fields every actuator state carries; their last_rejection enum has libs/robot's
// Rejection order.
template <class Step, class State>
void safety_to_idl(const Step& step, State& out) {
  out.limit_flags = step.cycle.flags;
  out.last_setpoint_seq = step.status.following_seq;
  out.setpoints_rejected = step.status.setpoints_rejected;
  out.last_rejection = static_cast<decltype(out.last_rejection)>(step.status.last_rejection);
}

constexpr std::pair<arm::Mode, mitori_control_ArmMode> kArmModes[] = {
    {arm::Mode::kHold, mitori_control_ARM_HOLD},
    {arm::Mode::kJointPosition, mitori_control_ARM_JOINT_POSITION},
    {arm::Mode::kCartesianPose, mitori_control_ARM_CARTESIAN_POSE},
};

constexpr std::pair<hand::Mode, mitori_control_HandMode> kHandModes[] = {
    {hand::Mode::kHold, mitori_control_HAND_HOLD},
    {hand::Mode::kPosition, mitori_control_HAND_POSITION},
    {hand::Mode::kGrasp, mitori_control_HAND_GRASP},
    {hand::Mode::kRelease, mitori_control_HAND_RELEASE},
};

}  // namespace

// kUnknown is what a foreign value reads as; sent, it is the safe one: hold.
mitori_control_ArmMode to_idl(arm::Mode m) { return idl_of(kArmModes, m).value_or(mitori_control_ARM_HOLD); }
arm::Mode from_idl(mitori_control_ArmMode m) { return core_of(kArmModes, m).value_or(arm::Mode::kUnknown); }
mitori_control_HandMode to_idl(hand::Mode m) { return idl_of(kHandModes, m).value_or(mitori_control_HAND_HOLD); }
hand::Mode from_idl(mitori_control_HandMode m) { return core_of(kHandModes, m).value_or(hand::Mode::kUnknown); }

void to_idl(const arm::Setpoint& s, mitori_control_ArmSetpoint& out) {
  out.stamp.seq = s.seq;
  out.stamp.stamp_ns = s.stamp_ns;
  out.valid_until_ns = s.valid_until_ns;
  out.mode = to_idl(s.mode);
  for (int i = 0; i < robot::kJoints; ++i) out.joint_position_rad[i] = s.q_rad[i];
  out.base_T_tcp.position_m = to_idl(s.base_p_tcp_m);
  const Eigen::Vector4d& q = s.base_q_tcp_wxyz;
  out.base_T_tcp.orientation = {q[0], q[1], q[2], q[3]};
}

arm::Setpoint from_idl(const mitori_control_ArmSetpoint& s) {
  arm::Setpoint out;
  out.seq = s.stamp.seq;
  out.stamp_ns = s.stamp.stamp_ns;
  out.valid_until_ns = s.valid_until_ns;
  out.mode = from_idl(s.mode);
  for (int i = 0; i < robot::kJoints; ++i) out.q_rad[i] = s.joint_position_rad[i];
  out.base_p_tcp_m = from_idl(s.base_T_tcp.position_m);
  // As sent: the controller's guard judges a quaternion that is not one.
  const auto& q = s.base_T_tcp.orientation;
  out.base_q_tcp_wxyz = Eigen::Vector4d(q.w, q.x, q.y, q.z);
  return out;
}

void to_idl(const hand::Setpoint& s, mitori_control_HandSetpoint& out) {
  out.stamp.seq = s.seq;
  out.stamp.stamp_ns = s.stamp_ns;
  out.valid_until_ns = s.valid_until_ns;
  out.mode = to_idl(s.mode);
  out.finger_count = static_cast<uint8_t>(s.finger_count);
  for (size_t i = 0; i < hand::kMaxFingers; ++i)
    for (size_t j = 0; j < robot::kFingerJoints; ++j) out.fingers[i].joint_position_rad[j] = s.q_rad[i][j];
  out.grasp_force_n = s.grasp_force_n;
}

hand::Setpoint from_idl(const mitori_control_HandSetpoint& s) {
  hand::Setpoint out;
  out.seq = s.stamp.seq;
  out.stamp_ns = s.stamp.stamp_ns;
  out.valid_until_ns = s.valid_until_ns;
  out.mode = from_idl(s.mode);
  out.finger_count = s.finger_count;
  for (size_t i = 0; i < hand::kMaxFingers; ++i)
    for (size_t j = 0; j < robot::kFingerJoints; ++j) out.q_rad[i][j] = s.fingers[i].joint_position_rad[j];
  out.grasp_force_n = s.grasp_force_n;
  return out;
}

void to_idl(const arm::ArmStep& step, mitori_control_ArmState& out) {
  out.mode = to_idl(step.cycle.mode);
  for (int i = 0; i < robot::kJoints; ++i) {
    out.joint_position_rad[i] = step.measured.q_rad[i];
    out.joint_velocity_rad_s[i] = step.measured.v_rad_s[i];
  }
  out.base_T_tcp = to_idl(step.base_T_tcp);
  safety_to_idl(step, out);
}

void to_idl(const hand::HandStep& step, size_t fingers, mitori_control_HandState& out) {
  out.mode = to_idl(step.cycle.mode);
  for (size_t i = 0; i < fingers && i < hand::kMaxFingers; ++i) {
    auto& f = out.fingers[i];
    for (size_t j = 0; j < robot::kFingerJoints; ++j) f.joint_position_rad[j] = step.reading.q_rad[i][j];
    f.fingertip_wrench = to_idl(step.reading.fingertip_wrench[i]);
    f.in_contact = step.reading.in_contact[i];
  }
  safety_to_idl(step, out);
}

}  // namespace mitori::bridge
