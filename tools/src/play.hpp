// `mitori play FILE.mcap`: republishes recorded raw samples with their recorded QoS and timing.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "live.hpp"

namespace mitori::tools {

struct PlayOptions {
  LiveOptions live;
  std::filesystem::path file;
  double rate = 1.0;  // 2 = twice as fast
  bool loop = false;
  double start_offset_s = 0;        // skip the first S seconds of the recording
  std::vector<std::string> topics;  // empty = all
  std::vector<std::string> remaps;  // from:=to
  bool start_paused = false;
  std::string name = "mitori-play";   // addressed by play_control commands
  std::vector<std::string> lockstep;  // subscriber names whose acks gate each sample
  unsigned wait_subscribers = 0;      // wait (up to --wait) for this many readers per topic
  double settle_s = 0.5;              // then this long, for the readers to match the writers too
  bool keep_timestamps = false;       // send the recorded source timestamps
  bool keyboard = true;               // space/s/q on a terminal
  bool quiet = false;
};
int play(const PlayOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
