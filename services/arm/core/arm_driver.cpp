#include "mitori/arm/arm_driver.hpp"

#include <stdexcept>

namespace mitori::arm {

std::unique_ptr<ArmDriver> make_arm_driver(const std::string& kind, const robot::JointMotion& initial) {
  if (kind == "simulated") return std::make_unique<SimulatedArmDriver>(initial);
  throw std::invalid_argument("driver '" + kind + "': the arm service has only 'simulated'");
}

}  // namespace mitori::arm
