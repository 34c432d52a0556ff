// Arm and hand setpoints between the controllers' cores and the data model (idl/control.idl):
// the arm and hand nodes read with these what every commander (the executor, the tests'
// commanders, the control-path benchmark) writes with them.
#pragma once

#include "mitori/arm/arm_controller.hpp"
#include "mitori/hand/hand_controller.hpp"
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

}  // namespace mitori::bridge
