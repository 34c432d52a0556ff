#include "mitori/hand/hand_session.hpp"

namespace mitori::hand {

HandSession::HandSession(HandController controller, std::unique_ptr<HandDriver> driver)
    : controller_(std::move(controller)),
      lifecycle_(std::move(driver)),
      period_(controller_.guard().timing().period_ns) {}

void HandSession::configure() {
  lifecycle_.configure();
  finish();
}

DriverStatus HandSession::activate(int64_t now_ns) {
  period_.restart();
  DriverStatus st = lifecycle_.activate_and_read(now_ns, period_.next(now_ns), out_.reading, last_good_);
  if (!st) {
    held();
    return st;
  }
  controller_.start(out_.reading.q_rad);
  out_.cycle = {};
  out_.cycle.command = out_.reading.q_rad;
  finish();
  return st;
}

const HandStep& HandSession::held() {
  out_.cycle.command = out_.reading.q_rad;
  out_.cycle.mode = Mode::kHold;
  out_.cycle.flags = kFlagHolding;
  out_.cycle.accepted = false;
  return finish();
}

const HandStep& HandSession::finish() {
  out_.status = lifecycle_.status(controller_.guard(), controller_.following_seq());
  return out_;
}

const HandStep& HandSession::step(const Setpoint* received, int64_t now_ns) {
  const int64_t period_ns = period_.next(now_ns);
  if (!lifecycle_.active()) {
    out_.cycle.rejection = robot::Rejection::kNone;
    return held();
  }
  // Read before the cycle: a grasping finger stops where its fingertip touches.
  if (!lifecycle_.read(now_ns, period_ns, out_.reading, last_good_)) return held();
  out_.cycle = controller_.cycle(received, now_ns, out_.reading.in_contact, why_);
  if (!lifecycle_.check("write",
                        lifecycle_.driver().write(now_ns, period_ns,
                                                  {out_.cycle.command, out_.cycle.mode, out_.cycle.grasp_force_n})))
    return held();
  // And after it: the state names what this cycle's command reached, as the arm's does.
  if (!lifecycle_.read(now_ns, period_ns, out_.reading, last_good_)) return held();
  return finish();
}

}  // namespace mitori::hand
