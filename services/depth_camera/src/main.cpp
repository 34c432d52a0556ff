// mitori-depth-camera: the depth camera, simulated (multi-baseline stereo) or played back from a
// folder of a real sensor's images.
#include "depth_camera_node.hpp"
#include "mitori/runtime/runner.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"depth_camera", "Depth camera: renders world_truth (or plays a folder of depth images) into depth_frames", true},
      [](runtime::ConfigMap& config) {
        return depth_camera::make_node(depth_camera::DepthCameraConfig::from(config));
      });
}
