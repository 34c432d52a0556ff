// `mitori echo TOPIC`: samples as JSON lines, decoded from the type the writers advertise.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "live.hpp"

namespace mitori::tools {

struct EchoOptions {
  LiveOptions live;
  std::string topic;
  uint64_t count = 0;  // 0 = until Ctrl-C
  std::string field;   // print only this member (a.b, a.3.b or a[3].b)
  bool full = false;   // large arrays in full instead of summarised
  std::size_t summary_threshold = 64;
  bool with_info = false;  // wrap each sample with its source timestamp and size
  bool show_type = false;  // print the discovered type as IDL first
};
int echo(const EchoOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
