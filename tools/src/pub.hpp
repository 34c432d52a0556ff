// `mitori pub TOPIC JSON`: publishes a sample of one of the mesh's own topics, from JSON.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "live.hpp"

namespace mitori::tools {

struct PubOptions {
  LiveOptions live;
  std::string topic;
  std::string json;             // the sample; members left out are zero/empty
  double rate_hz = 0;           // 0 = publish `count` samples as fast as the QoS allows
  uint64_t count = 1;           // 0 = until Ctrl-C
  double wait_matched_s = 1.0;  // wait this long for a reader before the first sample
  bool quiet = false;
};
int pub(const PubOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
