// The hand's hardware behind one interface, as the arm's: the loop reads the fingers and their
// fingertip sensors, computes, writes the command, once a cycle. The simulated driver's
// fingers follow the command and its sensors report what the world's contact physics says
// they feel (`feel`, fed by the node from the simulation's hand_contact topic).
#pragma once

#include <memory>
#include <string>

#include "mitori/hand/hand_controller.hpp"

namespace mitori::hand {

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
  virtual HandReading read() = 0;
  virtual void write(const HandCommand& command) = 0;
  virtual std::string describe() const = 0;
};

class SimulatedHandDriver final : public HandDriver {
 public:
  explicit SimulatedHandDriver(const FingerArray& initial) { reading_.q_rad = initial; }
  HandReading read() override { return reading_; }
  void write(const HandCommand& command) override { reading_.q_rad = command.q_rad; }
  std::string describe() const override { return "simulated (fingertips from the world's contact physics)"; }

  // What the fingertips feel now; until the world says otherwise, nothing.
  void feel(const std::array<spatial::Wrench, kMaxFingers>& wrenches, const std::array<bool, kMaxFingers>& touching) {
    reading_.fingertip_wrench = wrenches;
    reading_.in_contact = touching;
  }

 private:
  HandReading reading_;
};

}  // namespace mitori::hand
