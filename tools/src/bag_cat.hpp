// `mitori bag cat FILE --json`: every sample decoded from the schema stored in the file, so it
// works on a machine with no mesh and no mitori types.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace mitori::tools {

struct BagCatOptions {
  std::filesystem::path file;
  std::vector<std::string> topics;  // empty = all
  bool full = false;                // large arrays in full
  std::size_t summary_threshold = 64;
  std::string field;        // only this member of each sample
  std::uint64_t limit = 0;  // 0 = every message
};
int bag_cat(const BagCatOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
