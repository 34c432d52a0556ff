// The hand service's state without DDS or a clock: the HandController and the HandDriver,
// stepped once a cycle with the newest setpoint (or none) and the time, with the arm session's
// lifecycle and fault policy (mitori/arm/arm_session.hpp): nothing is written unless the driver
// is active; a fault in any driver call holds the fingers where they were last measured (the
// grasp force kept, so a held part is not dropped), deactivates the driver and names the call
// and the reason in fault(); recover() activates again and the controller starts afresh there.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "mitori/hand/hand_controller.hpp"
#include "mitori/hand/hand_driver.hpp"

namespace mitori::hand {

// What the node publishes after one step.
struct HandStep {
  CycleResult cycle;    // what the hand did (a hold while the driver is not active)
  HandReading reading;  // the fingers and fingertips after this cycle's command
  robot::SessionStatus status;
};

class HandSession {
 public:
  HandSession(HandController controller, std::unique_ptr<HandDriver> driver);

  void configure();  // throws std::runtime_error naming the driver and its reason
  DriverStatus activate(int64_t now_ns);
  DriverStatus recover(int64_t now_ns) { return activate(now_ns); }
  void deactivate() { lifecycle_.deactivate(); }

  // One cycle; real-time as ArmSession::step. The result stays valid until the next call.
  const HandStep& step(const Setpoint* received, int64_t now_ns);

  const HandController& controller() const { return controller_; }
  HandDriver& driver() { return lifecycle_.driver(); }
  const HandDriver& driver() const { return lifecycle_.driver(); }
  robot::DriverState driver_state() const { return lifecycle_.state(); }
  const std::string& fault() const { return lifecycle_.fault(); }
  const std::string& why() const { return why_; }

 private:
  const HandStep& held();
  const HandStep& finish();

  HandController controller_;
  robot::DriverLifecycle<HandDriver> lifecycle_;
  HandStep out_;
  HandReading last_good_;
  std::string why_;
  robot::CyclePeriod period_;
};

}  // namespace mitori::hand
