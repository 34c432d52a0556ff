// mitori-perception: object poses from depth frames by weighted 3D template matching.
#include "mitori/runtime/runner.hpp"
#include "perception_node.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"perception",
       "Perception: object poses from depth frames by background subtraction, segmentation and weighted ICP "
       "(reads depth_frames, writes object_poses)",
       true},
      [](runtime::ConfigMap& config) {
        return std::make_unique<perception::PerceptionNode>(perception::PerceptionConfig::from(config));
      });
}
