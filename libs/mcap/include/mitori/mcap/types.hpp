// The MCAP vocabulary shared by the writer, the reader and recovery (https://mcap.dev/spec).
// Pure C++: no DDS. Times are nanoseconds since the epoch, as the recorder stamps them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mitori::mcap {

enum class Compression { None, Zstd, Lz4 };

// "none" | "zstd" | "lz4" (the CLI spelling); nullopt otherwise.
std::optional<Compression> parse_compression(std::string_view name);
// The spelling inside the file: "", "zstd", "lz4".
std::string_view compression_name(Compression c);

struct WriterOptions {
  Compression compression = Compression::Zstd;
  // Level 1 by default: the recorder has to keep up with >1 GB/s of camera samples.
  int compression_level = 1;
  // Uncompressed bytes of records after which the open chunk is closed and written.
  std::uint64_t chunk_size = 4 * 1024 * 1024;
  std::string profile;  // "" for plain DDS files
  std::string library = "mitori";
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::span<const std::byte> data;
};

// Steady-state I/O errors are values, never exceptions: a full disk must not lose what was
// already written.
struct IoStatus {
  bool ok = true;
  std::string error;
  explicit operator bool() const { return ok; }
};

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

// One chunk, as its ChunkIndex record (or, in a file without summary, its Chunk record) says.
struct ChunkInfo {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;  // of the Chunk record's opcode
  std::uint64_t chunk_length = 0;        // of the whole Chunk record
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;  // as in the file: "", "zstd", "lz4"
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
  // Messages per channel, from the MessageIndex record sizes (or the scan of the chunk).
  std::map<std::uint16_t, std::uint64_t> message_counts;
};

struct MessageView {
  const Channel* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::span<const std::byte> data;  // valid only during the callback
};

// A file that is not the MCAP it claims to be: the message names the file, the byte offset and
// what was wrong there.
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& what, std::uint64_t offset) : std::runtime_error(what), offset_(offset) {}
  std::uint64_t offset() const { return offset_; }

 private:
  std::uint64_t offset_;
};

}  // namespace mitori::mcap
