// mitori-sim-cell: the simulated robot cell of the execution, its contact physics driven by the arm.
#include "mitori/runtime/runner.hpp"
#include "sim_cell_node.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"sim_cell",
       "Simulated robot cell: the block and the grasped peg, stepped by every arm_state (writes world_truth of "
       "world cell, hand_contact, peg_placement)",
       true},
      [](runtime::ConfigMap& config) -> std::unique_ptr<runtime::Service> {
        return std::make_unique<world::SimCellNode>(world::SimCellConfig::from(config));
      });
}
