// mitori-world: the simulated world of the observation, a person's peg-in-hole demonstration.
// The robot cell of the execution is its own program, mitori-sim-cell.
#include "mitori/runtime/runner.hpp"
#include "world_node.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(argc, argv,
                      {"world",
                       "Simulated world: a person's demonstration of the peg-in-hole (writes world_truth of world sim, "
                       "demonstration_events)",
                       true},
                      [](runtime::ConfigMap& config) -> std::unique_ptr<runtime::Service> {
                        // `mode` chose between the two programs this binary once held.
                        const std::string mode = config.text("mode", "demonstration", 16);
                        if (mode == "execution")
                          throw runtime::ConfigError(config.source() +
                                                     ": field 'mode', value 'execution': the robot cell is its own "
                                                     "program now, mitori-sim-cell (deployment program: sim_cell; "
                                                     "config: deploy/config/sim_cell.yaml)");
                        if (mode != "demonstration")
                          throw runtime::ConfigError(config.source() + ": field 'mode', value '" + mode +
                                                     "': mitori-world plays a demonstration (leave 'mode' out)");
                        return std::make_unique<world::WorldNode>(world::WorldConfig::from(config));
                      });
}
