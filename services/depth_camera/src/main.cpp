// mitori-depth-camera: the simulated multi-baseline stereo depth camera.
#include "depth_camera_node.hpp"
#include "mitori/runtime/runner.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(argc, argv, {"depth_camera", "Simulated stereo depth camera: renders world_truth into depth_frames"},
                      [](runtime::ConfigMap& config) {
                        return std::make_unique<depth_camera::DepthCameraNode>(
                            depth_camera::DepthCameraConfig::from(config));
                      });
}
