// mitori-hand: a multi-finger hand with fingertip force/torque sensors behind its driver.
#include "hand_node.hpp"
#include "mitori/runtime/runner.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"hand",
       "Hand service: fingers, fingertip 6-axis sensors, grasp and release (reads hand_setpoint and, with the "
       "simulated driver, hand_contact; writes hand_state)"},
      [](runtime::ConfigMap& config) { return std::make_unique<hand::HandNode>(hand::HandConfig::from(config)); });
}
