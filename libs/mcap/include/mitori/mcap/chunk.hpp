// Internal: opening one Chunk record of a mapped file, shared by the reader and recovery.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mitori/mcap/codec.hpp"
#include "mitori/mcap/wire.hpp"

namespace mitori::mcap::chunk {

// Decompresses the Chunk record at `offset` of `file` into `out` and checks its CRC (when
// asked and the writer stored one). Throws FormatError naming `path` and the chunk offset.
wire::ChunkHeader open(std::span<const std::byte> file, std::uint64_t offset, const std::string& path,
                       codec::Decompressor& d, std::vector<std::byte>& out, bool validate_crc);

// Calls f(record) for every record of decompressed chunk contents; a record running past the
// end throws FormatError naming the chunk.
template <typename F>
void for_each_record(std::span<const std::byte> records, std::uint64_t chunk_offset, const std::string& path, F&& f);

[[noreturn]] void fail(const std::string& path, std::uint64_t chunk_offset, const std::string& what);

template <typename F>
void for_each_record(std::span<const std::byte> records, std::uint64_t chunk_offset, const std::string& path, F&& f) {
  std::uint64_t pos = 0;
  for (;;) {
    const wire::RecordAt r = wire::record_at(records, pos);
    if (r.state == wire::RecordAt::State::End) return;
    if (r.state == wire::RecordAt::State::Truncated) {
      fail(path, chunk_offset, "record at byte " + std::to_string(pos) + " of its contents runs past the chunk end");
    }
    f(r);
    pos = r.next;
  }
}

}  // namespace mitori::mcap::chunk
