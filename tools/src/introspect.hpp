// `mitori topics` and `mitori info TOPIC`: what is on the domain, from discovery alone.
#pragma once

#include <ostream>
#include <string>

#include "live.hpp"

namespace mitori::tools {

struct TopicsOptions {
  LiveOptions live;
  double settle_s = 1.0;  // discovery of a running domain takes a few hundred ms
  bool json = false;
  bool types = false;    // each name with its type (`ros2 topic list -t`)
  bool verbose = false;  // types, writer/reader counts, every endpoint's process, the participants
};
int topics(const TopicsOptions& options, std::ostream& out, std::ostream& err);

struct InfoOptions {
  LiveOptions live;
  std::string topic;
  double settle_s = 1.0;
};
int info(const InfoOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
