// The hand's hardware behind one interface, with the arm's lifecycle (configure, activate,
// deactivate; write and read once a cycle with the time and the period, each returning a
// DriverStatus): the fingers and their fingertip sensors. The simulated driver is one
// implementation; a real hand's driver is its own target registered under a name config
// selects (services/arm/README.md).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "mitori/hand/hand_controller.hpp"
#include "mitori/robot/driver.hpp"
#include "mitori/spatial/spatial.hpp"

namespace mitori::hand {

using robot::DriverStatus;

struct HandReading {
  FingerArray q_rad{};
  std::array<spatial::Wrench, kMaxFingers> fingertip_wrench{};  // each in its fingertip frame
  std::array<bool, kMaxFingers> in_contact{};
};

struct HandCommand {
  FingerArray q_rad{};
  Mode mode = Mode::kHold;
  double grasp_force_n = 0;
};

class HandDriver {
 public:
  virtual ~HandDriver() = default;
  virtual DriverStatus configure() = 0;
  virtual DriverStatus activate() = 0;
  virtual DriverStatus deactivate() = 0;
  // Real-time: called once a cycle while active, neither may allocate on success.
  virtual DriverStatus read(int64_t now_ns, int64_t period_ns, HandReading& reading) = 0;
  virtual DriverStatus write(int64_t now_ns, int64_t period_ns, const HandCommand& command) = 0;
  virtual std::string describe() const = 0;
};

// What every driver's factory gets: the simulated fingers start here (a real hand is where it is).
struct HandDriverSetup {
  FingerArray initial{};
};

using HandDriverRegistry = robot::DriverRegistry<HandDriver, HandDriverSetup>;

// The fingers follow the command; the fingertips feel what they are told (`feel`). The hand
// node feeds it from the simulation's hand_contact topic, and only for this driver: a real
// hand's sensors are read by its driver.
class SimulatedHandDriver final : public HandDriver {
 public:
  static constexpr const char* kName = "simulated";

  explicit SimulatedHandDriver(const HandDriverSetup& setup) { reading_.q_rad = setup.initial; }
  DriverStatus configure() override { return {}; }
  DriverStatus activate() override { return {}; }
  DriverStatus deactivate() override { return {}; }
  DriverStatus read(int64_t, int64_t, HandReading& reading) override {
    reading = reading_;
    return {};
  }
  DriverStatus write(int64_t, int64_t, const HandCommand& command) override {
    reading_.q_rad = command.q_rad;
    return {};
  }
  std::string describe() const override { return "simulated (fingertips from the world's contact physics)"; }

  // What the fingertips feel now; until the world says otherwise, nothing.
  void feel(const std::array<spatial::Wrench, kMaxFingers>& wrenches, const std::array<bool, kMaxFingers>& touching) {
    reading_.fingertip_wrench = wrenches;
    reading_.in_contact = touching;
  }

 private:
  HandReading reading_;
};

// The driver named in config ("simulated" or a registered one). Throws std::invalid_argument
// naming the drivers that are built for another name.
inline std::unique_ptr<HandDriver> make_hand_driver(const std::string& name, const HandDriverSetup& setup) {
  return HandDriverRegistry::make(name, setup);
}

// In the header, not a source file of the static core: every program that names the registry
// has the simulated driver, even one that links nothing else of the core.
inline const bool kSimulatedHandDriverRegistered =
    HandDriverRegistry::add<SimulatedHandDriver>(SimulatedHandDriver::kName);

}  // namespace mitori::hand
