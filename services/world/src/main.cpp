// mitori-world: the simulated world. `mode: demonstration` plays a person's peg-in-hole
// demonstration; `mode: execution` is the robot cell, its contact physics driven by the arm.
#include "cell_node.hpp"
#include "mitori/runtime/runner.hpp"
#include "world_node.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv, {"world", "Simulated world: a demonstration of the peg-in-hole, or the robot cell"},
      [](runtime::ConfigMap& config) -> std::unique_ptr<runtime::Service> {
        const std::string mode = config.text("mode", "demonstration", 16);
        if (mode == "execution") return std::make_unique<world::CellNode>(world::CellConfig::from(config));
        if (mode != "demonstration")
          throw runtime::ConfigError(config.source() + ": mode: '" + mode + "' is neither demonstration nor execution");
        return std::make_unique<world::WorldNode>(world::WorldConfig::from(config));
      });
}
