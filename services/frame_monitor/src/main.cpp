// mitori-frame-monitor: reports rate, loss and latency of the depth frame stream.
#include "frame_monitor_node.hpp"
#include "mitori/runtime/runner.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv, {"frame_monitor", "Reports rate, loss and latency of depth frames"}, [](runtime::ConfigMap& config) {
        return std::make_unique<frame_monitor::FrameMonitorNode>(frame_monitor::FrameMonitorConfig::from(config));
      });
}
