// The arm's hardware behind one interface (as ros2_control's hardware interface): the service's
// loop reads the joints, computes, writes the command, once a cycle. The simulated driver is
// chosen in config; a real PA10 driver (ARCNET servo board) would be another implementation.
#pragma once

#include <memory>
#include <string>

#include "mitori/robot/joint_motion.hpp"

namespace mitori::arm {

class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  virtual robot::JointMotion read() = 0;
  virtual void write(const robot::JointMotion& command) = 0;
  virtual std::string describe() const = 0;
};

// An ideal position servo: the joints are where they were last commanded. The world service
// simulates what the arm touches; the arm itself is taken as stiff, as the PA10 is beside the
// hand's soft fingers.
class SimulatedArmDriver final : public ArmDriver {
 public:
  explicit SimulatedArmDriver(const robot::JointMotion& initial) : joints_(initial) {}
  robot::JointMotion read() override { return joints_; }
  void write(const robot::JointMotion& command) override { joints_ = command; }
  std::string describe() const override { return "simulated (ideal position servo)"; }

 private:
  robot::JointMotion joints_;
};

// The driver named in config ("simulated"). Throws std::invalid_argument for another name.
std::unique_ptr<ArmDriver> make_arm_driver(const std::string& kind, const robot::JointMotion& initial);

}  // namespace mitori::arm
