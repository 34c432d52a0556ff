// A line a session core's step leaves for its node to log. The cores have no logger (they run
// in tests, the benchmarks and the offline tools as well), so what happened is a value; the
// node logs it at its level (runtime::log_notes).
#pragma once

#include <string>
#include <vector>

namespace mitori::session {

struct Note {
  enum Level { kDebug, kInfo, kWarn, kError } level = kInfo;
  std::string text;
};

using Notes = std::vector<Note>;

}  // namespace mitori::session
