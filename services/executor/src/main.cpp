// mitori-executor: runs sub-skill commands as hybrid force/position loops against the arm and hand.
#include "executor_node.hpp"
#include "mitori/runtime/runner.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"executor",
       "Skill executor: sub-skills as the hybrid loop of eq. 5.2 over DDS (reads skill_command, arm_state, "
       "hand_state; writes arm_setpoint, skill_status)"},
      [](runtime::ConfigMap& config) {
        return std::make_unique<executor::ExecutorNode>(executor::ExecutorConfig::from(config));
      });
}
