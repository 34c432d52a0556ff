// mitori-planner: plans the task model into sub-skill commands and sends them one at a time.
#include "mitori/runtime/runner.hpp"
#include "planner_node.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"planner",
       "Planner: the task model as sub-skill commands, sent one at a time (reads task_model, skill_status; "
       "writes skill_plan, skill_command, plan_outcome)"},
      [](runtime::ConfigMap& config) {
        return std::make_unique<planner::PlannerNode>(planner::PlannerConfig::from(config));
      });
}
