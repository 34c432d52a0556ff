// Internal: the byte-level encoding of MCAP records (little-endian, length-prefixed). Used by
// the writer, reader and recovery; not part of the stable API.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mitori/mcap/types.hpp"

namespace mitori::mcap::wire {

static_assert(std::endian::native == std::endian::little, "the encoders copy integers as they lie in memory");

inline constexpr std::byte kMagic[8] = {std::byte{0x89}, std::byte{'M'}, std::byte{'C'},  std::byte{'A'},
                                        std::byte{'P'},  std::byte{'0'}, std::byte{'\r'}, std::byte{'\n'}};
inline constexpr std::size_t kMagicSize = sizeof(kMagic);
inline constexpr std::size_t kRecordPrefix = 9;  // opcode u8 + length u64
inline constexpr std::size_t kFooterBody = 20;
inline constexpr std::size_t kFooterRecord = kRecordPrefix + kFooterBody;

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

std::string_view op_name(std::uint8_t op);

using Buffer = std::vector<std::byte>;

inline void put_raw(Buffer& b, const void* p, std::size_t n) {
  const auto* bytes = static_cast<const std::byte*>(p);
  b.insert(b.end(), bytes, bytes + n);
}
template <typename T>
void put(Buffer& b, T v) {
  put_raw(b, &v, sizeof v);
}
inline void put_string(Buffer& b, std::string_view s) {
  put(b, static_cast<std::uint32_t>(s.size()));
  put_raw(b, s.data(), s.size());
}
void put_string_map(Buffer& b, const std::map<std::string, std::string>& m);
void put_count_map(Buffer& b, const std::map<std::uint16_t, std::uint64_t>& m);

// Starts a record; finish_record() fills in its length once the body is appended.
inline std::size_t begin_record(Buffer& b, Op op) {
  put(b, static_cast<std::uint8_t>(op));
  const std::size_t at = b.size();
  put(b, std::uint64_t{0});
  return at;
}
inline void finish_record(Buffer& b, std::size_t length_at) {
  const auto length = static_cast<std::uint64_t>(b.size() - length_at - sizeof(std::uint64_t));
  std::memcpy(b.data() + length_at, &length, sizeof length);
}

void put_schema(Buffer& b, const Schema& s);
void put_channel(Buffer& b, const Channel& c);

// Reads a record body; any overrun throws FormatError naming `context` and base + position.
class Cursor {
 public:
  Cursor(std::span<const std::byte> data, std::uint64_t base, std::string context)
      : data_(data), base_(base), context_(std::move(context)) {}

  template <typename T>
  T get() {
    T v;
    std::memcpy(&v, take(sizeof v).data(), sizeof v);
    return v;
  }
  std::string string() { return std::string(view(get<std::uint32_t>())); }
  std::string_view view(std::uint64_t n) {
    const auto s = take(n);
    return {reinterpret_cast<const char*>(s.data()), s.size()};
  }
  std::span<const std::byte> take(std::uint64_t n);
  std::span<const std::byte> rest() { return take(remaining()); }
  std::map<std::string, std::string> string_map();
  std::map<std::uint16_t, std::uint64_t> count_map();

  std::uint64_t remaining() const { return data_.size() - pos_; }
  std::uint64_t position() const { return pos_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::span<const std::byte> data_;
  std::uint64_t pos_ = 0;
  std::uint64_t base_;
  std::string context_;
};

Schema parse_schema(Cursor& c);
Channel parse_channel(Cursor& c);

struct MessageHeader {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
};
inline constexpr std::size_t kMessageHeaderSize = 2 + 4 + 8 + 8;
MessageHeader parse_message_header(std::span<const std::byte> body);

struct ChunkHeader {
  std::uint64_t message_start_time, message_end_time, uncompressed_size;
  std::uint32_t uncompressed_crc;
  std::string compression;
  std::span<const std::byte> records;  // compressed
};
ChunkHeader parse_chunk(Cursor& c);

// One record of a byte range, as found at `offset`: either complete, or why not.
struct RecordAt {
  enum class State { Complete, End, Truncated } state;
  std::uint8_t opcode = 0;
  std::uint64_t offset = 0;
  std::span<const std::byte> body;
  std::uint64_t next = 0;      // offset after the record
  std::uint64_t declared = 0;  // body length the record claims
};
RecordAt record_at(std::span<const std::byte> data, std::uint64_t offset);

}  // namespace mitori::mcap::wire
