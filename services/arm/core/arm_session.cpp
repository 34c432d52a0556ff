#include "mitori/arm/arm_session.hpp"

#include <stdexcept>

#include "mitori/robot/kinematics.hpp"

namespace mitori::arm {

ArmSession::ArmSession(ArmController controller, std::unique_ptr<ArmDriver> driver)
    : controller_(std::move(controller)),
      lifecycle_(std::move(driver)),
      period_(controller_.guard().timing().period_ns) {
  out_.base_T_tcp = robot::forward(controller_.model(), out_.measured.q_rad);
}

void ArmSession::configure() {
  lifecycle_.configure();
  finish();
}

DriverStatus ArmSession::activate(int64_t now_ns) {
  period_.restart();
  DriverStatus st = lifecycle_.activate_and_read(now_ns, period_.next(now_ns), out_.measured, last_good_);
  if (!st) {
    held();
    return st;
  }
  controller_.start(out_.measured);
  out_.cycle = {};
  out_.cycle.command = out_.measured;
  finish();
  return st;
}

const ArmStep& ArmSession::held() {
  out_.measured.v_rad_s.setZero();  // the brakes hold the joints
  out_.cycle.command = out_.measured;
  out_.cycle.mode = Mode::kHold;
  out_.cycle.flags = kFlagHolding;
  out_.cycle.accepted = false;
  return finish();
}

const ArmStep& ArmSession::finish() {
  out_.base_T_tcp = robot::forward(controller_.model(), out_.measured.q_rad);
  out_.status = lifecycle_.status(controller_.guard(), controller_.following_seq());
  return out_;
}

const ArmStep& ArmSession::step(const Setpoint* received, int64_t now_ns) {
  const int64_t period_ns = period_.next(now_ns);
  if (!lifecycle_.active()) {
    out_.cycle.rejection = robot::Rejection::kNone;
    return held();
  }
  out_.cycle = controller_.cycle(received, now_ns, why_);
  // The measurement after the command: the state names the joints this cycle's command reached,
  // as a position servo answering each command with its joints does.
  if (!lifecycle_.check("write", lifecycle_.driver().write(now_ns, period_ns, out_.cycle.command))) return held();
  if (!lifecycle_.read(now_ns, period_ns, out_.measured, last_good_)) return held();
  return finish();
}

std::unique_ptr<ArmSession> simulated_arm_session(const robot::ArmModel& model, const robot::SetpointTiming& timing,
                                                  const robot::Joints& start, int64_t now_ns) {
  ArmDriverSetup setup;
  setup.initial.q_rad = start;
  auto session =
      std::make_unique<ArmSession>(ArmController(model, timing), make_arm_driver(SimulatedArmDriver::kName, setup));
  session->configure();
  if (const robot::DriverStatus st = session->activate(now_ns); !st)
    throw std::runtime_error("simulated arm: " + st.reason());
  return session;
}

}  // namespace mitori::arm
