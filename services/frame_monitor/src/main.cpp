// mitori-frame-monitor: reports rate, loss and latency of the depth frame stream.
#include "frame_monitor_node.hpp"
#include "mitori/runtime/runner.hpp"

int main(int argc, char** argv) {
  using namespace mitori;
  return runtime::run(
      argc, argv,
      {"frame_monitor",
       "Frame monitor: reports the rate, loss and latency of depth frames (reads depth_frames, writes stream_stats)"},
      [](runtime::ConfigMap& config) {
        return std::make_unique<frame_monitor::FrameMonitorNode>(frame_monitor::FrameMonitorConfig::from(config));
      });
}
