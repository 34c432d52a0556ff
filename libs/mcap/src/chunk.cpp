#include "mitori/mcap/chunk.hpp"

#include <cstdio>

#include "mitori/mcap/crc.hpp"

namespace mitori::mcap::chunk {

void fail(const std::string& path, std::uint64_t chunk_offset, const std::string& what) {
  throw FormatError(path + ": chunk at offset " + std::to_string(chunk_offset) + ": " + what, chunk_offset);
}

wire::ChunkHeader open(std::span<const std::byte> file, std::uint64_t offset, const std::string& path,
                       codec::Decompressor& d, std::vector<std::byte>& out, bool validate_crc) {
  const wire::RecordAt r = wire::record_at(file, offset);
  if (r.state != wire::RecordAt::State::Complete || r.opcode != wire::kChunk) {
    fail(path, offset, "no complete Chunk record there");
  }
  const std::string context = path + ": chunk at offset " + std::to_string(offset);
  wire::Cursor c(r.body, offset + wire::kRecordPrefix, context);
  wire::ChunkHeader h = wire::parse_chunk(c);
  const std::string problem = d.decompress(h.compression, h.records, h.uncompressed_size, out);
  if (!problem.empty()) fail(path, offset, problem);
  if (validate_crc && h.uncompressed_crc != 0) {
    const std::uint32_t crc = crc32(out);
    if (crc != h.uncompressed_crc) {
      char buf[80];
      std::snprintf(buf, sizeof buf, "CRC mismatch (stored 0x%08x, computed 0x%08x)", h.uncompressed_crc, crc);
      fail(path, offset, buf);
    }
  }
  return h;
}

}  // namespace mitori::mcap::chunk
