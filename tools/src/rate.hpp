// `mitori hz TOPIC` and `mitori bw TOPIC`: rate, period spread and bandwidth of a live topic,
// from raw samples (nothing is decoded) with a keep-all reader, so bursts and large frames are
// counted, not dropped.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "live.hpp"

namespace mitori::tools {

struct RateOptions {
  LiveOptions live;
  std::string topic;
  std::size_t window = 10000;   // samples
  double report_s = 1.0;        // a line every this many seconds
  double duration_s = 0;        // 0 = until Ctrl-C
  bool reception_time = false;  // time samples by when they were received, not their source stamp
  bool json = false;            // one JSON object per report
};
enum class RateMode { kHz, kBw };
int rate(RateMode mode, const RateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
