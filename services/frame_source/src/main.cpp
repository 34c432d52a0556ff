// mitori-frame-source: publishes synthetic depth frames.
#include "frame_source_node.hpp"
#include "mitori/runtime/runner.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv, {"frame_source", "Frame source: publishes synthetic depth frames (writes depth_frames)"},
      [](runtime::ConfigMap& config) {
        return std::make_unique<frame_source::FrameSourceNode>(frame_source::FrameSourceConfig::from(config));
      });
}
