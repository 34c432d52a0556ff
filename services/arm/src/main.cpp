// mitori-arm: the 7-joint arm (PA10-7C) behind its driver, with its own safety watchdog.
#include "arm_node.hpp"
#include "mitori/runtime/runner.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"arm",
       "Arm service: PA10-7C kinematics, limits and setpoint safety, fixed-rate loop (reads arm_setpoint, "
       "writes arm_state)"},
      [](runtime::ConfigMap& config) { return std::make_unique<arm::ArmNode>(arm::ArmConfig::from(config)); });
}
