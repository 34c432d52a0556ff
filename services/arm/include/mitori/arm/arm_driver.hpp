// The arm's hardware behind one interface (as ros2_control's hardware interface): configured
// once (the bus, the servo board), activated (brakes released, the servo follows write),
// deactivated (brakes on); once a cycle written and read with the cycle's time and the period
// since the last one. Every call returns a DriverStatus, so a bus fault is a value the
// ArmSession turns into a held arm and a health state, never an exception that ends the
// process. The simulated driver is one implementation; a real one (the PA10's ARCNET servo
// board) is its own target that registers itself under a name config selects
// (services/arm/README.md).
#pragma once

#include <memory>
#include <string>

#include "mitori/robot/driver.hpp"
#include "mitori/robot/joint_motion.hpp"

namespace mitori::arm {

using robot::DriverStatus;

class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  virtual DriverStatus configure() = 0;
  virtual DriverStatus activate() = 0;
  virtual DriverStatus deactivate() = 0;
  // Real-time: called once a cycle while active, neither may allocate on success.
  virtual DriverStatus write(int64_t now_ns, int64_t period_ns, const robot::JointMotion& command) = 0;
  virtual DriverStatus read(int64_t now_ns, int64_t period_ns, robot::JointMotion& measured) = 0;
  virtual std::string describe() const = 0;
};

// What every driver's factory gets: where the simulated arm starts (a real arm is where it is).
struct ArmDriverSetup {
  robot::JointMotion initial;
};

using ArmDriverRegistry = robot::DriverRegistry<ArmDriver, ArmDriverSetup>;

// An ideal position servo: the joints are where they were last commanded. The world service
// simulates what the arm touches; the arm itself is taken as stiff, as the PA10 is beside the
// hand's soft fingers.
class SimulatedArmDriver final : public ArmDriver {
 public:
  static constexpr const char* kName = "simulated";

  explicit SimulatedArmDriver(const ArmDriverSetup& setup) : joints_(setup.initial) {}
  DriverStatus configure() override { return {}; }
  DriverStatus activate() override { return {}; }
  DriverStatus deactivate() override { return {}; }
  DriverStatus write(int64_t, int64_t, const robot::JointMotion& command) override {
    joints_ = command;
    return {};
  }
  DriverStatus read(int64_t, int64_t, robot::JointMotion& measured) override {
    measured = joints_;
    return {};
  }
  std::string describe() const override { return "simulated (ideal position servo)"; }

 private:
  robot::JointMotion joints_;
};

// The driver named in config ("simulated" or a registered one). Throws std::invalid_argument
// naming the drivers that are built for another name.
inline std::unique_ptr<ArmDriver> make_arm_driver(const std::string& name, const ArmDriverSetup& setup) {
  return ArmDriverRegistry::make(name, setup);
}

// In the header, not a source file of the static core: every program that names the registry
// has the simulated driver, even one that links nothing else of the core.
inline const bool kSimulatedArmDriverRegistered = ArmDriverRegistry::add<SimulatedArmDriver>(SimulatedArmDriver::kName);

}  // namespace mitori::arm
