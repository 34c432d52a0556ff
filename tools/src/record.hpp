// `mitori record`: raw serialized samples of live topics into MCAP, with loss counted live.
#pragma once

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "live.hpp"
#include "mitori/mcap/types.hpp"

namespace mitori::tools {

struct RecordOptions {
  LiveOptions live;
  std::filesystem::path output;
  std::vector<std::string> topics;  // explicit topics
  std::string regex;                // or topics matching this
  bool all = false;                 // or every topic
  std::string exclude;              // minus topics matching this
  mcap::Compression compression = mcap::Compression::Zstd;
  int compression_level = 1;
  std::uint64_t chunk_size = 4 * 1024 * 1024;
  std::uint64_t split_size = 0;  // bytes; 0 = no split
  double split_duration_s = 0;   // 0 = no split
  double duration_s = 0;         // 0 = until Ctrl-C
  bool fail_on_loss = false;
  double flush_s = 1.0;                // a chunk is closed at least this often (what kill -9 can lose)
  std::size_t queue_bytes = 1u << 30;  // samples waiting for the disk; DDS takes wait beyond this
  bool quiet = false;
  bool overwrite = false;  // else an existing output (or part of a split one) is refused
};
// Exit codes: 0 ok, 1 error (the file so far stays readable or recoverable), an existing
// output without --overwrite, or no topic found to record; 3 loss with --fail-on-loss.
int record(const RecordOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
