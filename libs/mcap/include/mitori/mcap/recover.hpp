// Recovery of a file whose summary was never written (the recorder was killed, the disk filled).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "mitori/mcap/types.hpp"

namespace mitori::mcap {

struct RecoverReport {
  std::uint64_t chunks_recovered = 0;
  std::uint64_t messages_recovered = 0;
  std::uint64_t bytes_dropped = 0;  // from the first unusable record to the end of the input
  bool was_complete = false;        // the input had its DataEnd and closing magic
  std::string stopped_because;      // "" when the whole data section was read
};

// Copies every complete, CRC-valid chunk (and the schemas, channels and metadata before it) of
// `in` into a new, fully indexed file `out`, stopping at the first truncated or corrupt record.
// Messages are re-chunked with `options_for_output`; an empty profile there keeps the input's.
// Throws FormatError if `in` is not MCAP at all (bad magic or header), std::runtime_error if
// `out` cannot be written.
RecoverReport recover(const std::filesystem::path& in, const std::filesystem::path& out,
                      WriterOptions options_for_output);

}  // namespace mitori::mcap
