// The arm service's state without DDS or a clock: the ArmController and the ArmDriver, stepped
// once a cycle with the newest setpoint (or none) and the time. The node only takes, converts,
// steps and publishes; the control-path benchmark steps this same session.
//
// Lifecycle: configure() (a setup failure throws), activate() (the controller starts holding at
// the measured joints), step() ... step(), deactivate() (also on destruction). Nothing is written
// to the driver unless it is active. A fault in any driver call holds the arm: the driver is
// deactivated (brakes on), the controller is no longer stepped, the state reports holding at the
// last measured joints and fault() names the call and the reason. It stays held until recover()
// (activate() again), which starts the controller afresh at the measured joints, so the arm only
// moves again on a new valid setpoint. Recovery is not automatic: a bus that failed once is not
// trusted to drive the arm until someone decides so.
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <string_view>

#include "mitori/arm/arm_controller.hpp"
#include "mitori/arm/arm_driver.hpp"

namespace mitori::arm {

// What the node publishes after one step.
struct ArmStep {
  CycleResult cycle;            // what the arm did (a hold while the driver is not active)
  robot::JointMotion measured;  // the driver's joints after this cycle's command
  Eigen::Isometry3d base_T_tcp = Eigen::Isometry3d::Identity();  // of `measured`
  robot::SessionStatus status;
};

class ArmSession {
 public:
  ArmSession(ArmController controller, std::unique_ptr<ArmDriver> driver);

  // Throws std::runtime_error naming the driver and its reason.
  void configure();
  // Activates the driver and starts the controller at the joints it reads. A failure holds, as
  // a fault in a cycle does (the returned status says why, as fault() does).
  DriverStatus activate(int64_t now_ns);
  DriverStatus recover(int64_t now_ns) { return activate(now_ns); }
  void deactivate() { lifecycle_.deactivate(); }

  // One cycle. `received`: the newest setpoint since the last cycle, or null. Real-time: does not
  // allocate while the driver is active and the setpoint valid. The result stays valid until
  // the next call.
  const ArmStep& step(const Setpoint* received, int64_t now_ns);

  const ArmController& controller() const { return controller_; }
  const ArmDriver& driver() const { return lifecycle_.driver(); }
  robot::DriverState driver_state() const { return lifecycle_.state(); }
  const std::string& fault() const { return lifecycle_.fault(); }
  // Why this cycle's setpoint was rejected (when step().cycle.rejection says it was).
  const std::string& why() const { return why_; }

 private:
  const ArmStep& held();
  const ArmStep& finish();

  ArmController controller_;
  robot::DriverLifecycle<ArmDriver> lifecycle_;
  ArmStep out_;
  robot::JointMotion last_good_;
  std::string why_;
  robot::CyclePeriod period_;
};

// The arm service's session on its simulated driver with the joints at `start`, configured and
// active: what the offline execution and the control-path benchmark step. Throws
// std::runtime_error when it cannot be activated.
std::unique_ptr<ArmSession> simulated_arm_session(const robot::ArmModel& model, const robot::SetpointTiming& timing,
                                                  const robot::Joints& start, int64_t now_ns);

}  // namespace mitori::arm
