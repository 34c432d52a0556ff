// Arm and hand setpoints between the controllers' cores and the data model (idl/control.idl):
// the arm and hand nodes read with these what every commander (the executor, the tests'
// commanders, the control-path benchmark) writes with them; and the states the nodes (and the
// benchmark's arm) publish from their sessions' steps.
#pragma once

#include "mitori/arm/arm_session.hpp"
#include "mitori/hand/hand_session.hpp"
#include "mitori/idl/control.h"

namespace mitori::bridge {

mitori_control_ArmMode to_idl(arm::Mode mode);
arm::Mode from_idl(mitori_control_ArmMode mode);  // kUnknown for a value no enumerator has
mitori_control_HandMode to_idl(hand::Mode mode);
hand::Mode from_idl(mitori_control_HandMode mode);

// Stamp, mode, targets and validity; the arm or hand id is the caller's.
void to_idl(const arm::Setpoint& setpoint, mitori_control_ArmSetpoint& out);
arm::Setpoint from_idl(const mitori_control_ArmSetpoint& in);
void to_idl(const hand::Setpoint& setpoint, mitori_control_HandSetpoint& out);
hand::Setpoint from_idl(const mitori_control_HandSetpoint& in);

// Mode, joints (and the arm's tool pose, the hand's fingertips), limit flags and the setpoint
// safety fields of one step; the id, the stamp and the hand's finger_count are the caller's.
// Real-time: no allocation.
void to_idl(const arm::ArmStep& step, mitori_control_ArmState& out);
void to_idl(const hand::HandStep& step, size_t fingers, mitori_control_HandState& out);

}  // namespace mitori::bridge
