// mitori-world: the simulated world; plays a person's peg-in-hole demonstration.
#include "mitori/runtime/runner.hpp"
#include "world_node.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(argc, argv, {"world", "Simulated world: truth of the peg-in-hole scene and a demonstration"},
                      [](runtime::ConfigMap& config) {
                        return std::make_unique<world::WorldNode>(world::WorldConfig::from(config));
                      });
}
