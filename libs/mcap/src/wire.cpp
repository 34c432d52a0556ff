#include "mitori/mcap/wire.hpp"

namespace mitori::mcap::wire {

std::string_view op_name(std::uint8_t op) {
  switch (op) {
    case kHeader: return "Header";
    case kFooter: return "Footer";
    case kSchema: return "Schema";
    case kChannel: return "Channel";
    case kMessage: return "Message";
    case kChunk: return "Chunk";
    case kMessageIndex: return "MessageIndex";
    case kChunkIndex: return "ChunkIndex";
    case kAttachment: return "Attachment";
    case kAttachmentIndex: return "AttachmentIndex";
    case kStatistics: return "Statistics";
    case kMetadata: return "Metadata";
    case kMetadataIndex: return "MetadataIndex";
    case kSummaryOffset: return "SummaryOffset";
    case kDataEnd: return "DataEnd";
    default: return "unknown";
  }
}

void put_string_map(Buffer& b, const std::map<std::string, std::string>& m) {
  const std::size_t at = b.size();
  put(b, std::uint32_t{0});
  for (const auto& [k, v] : m) {
    put_string(b, k);
    put_string(b, v);
  }
  const auto length = static_cast<std::uint32_t>(b.size() - at - sizeof(std::uint32_t));
  std::memcpy(b.data() + at, &length, sizeof length);
}

void put_count_map(Buffer& b, const std::map<std::uint16_t, std::uint64_t>& m) {
  put(b, static_cast<std::uint32_t>(m.size() * (sizeof(std::uint16_t) + sizeof(std::uint64_t))));
  for (const auto& [k, v] : m) {
    put(b, k);
    put(b, v);
  }
}

void put_schema(Buffer& b, const Schema& s) {
  const auto at = begin_record(b, kSchema);
  put(b, s.id);
  put_string(b, s.name);
  put_string(b, s.encoding);
  put_string(b, s.data);  // a u32-length byte array, encoded like a string
  finish_record(b, at);
}

void put_channel(Buffer& b, const Channel& c) {
  const auto at = begin_record(b, kChannel);
  put(b, c.id);
  put(b, c.schema_id);
  put_string(b, c.topic);
  put_string(b, c.message_encoding);
  put_string_map(b, c.metadata);
  finish_record(b, at);
}

std::span<const std::byte> Cursor::take(std::uint64_t n) {
  if (n > remaining()) {
    fail("needs " + std::to_string(n) + " bytes, only " + std::to_string(remaining()) + " left");
  }
  const auto s = data_.subspan(pos_, n);
  pos_ += n;
  return s;
}

std::map<std::string, std::string> Cursor::string_map() {
  const auto length = get<std::uint32_t>();
  Cursor inner(take(length), base_ + pos_ - length, context_);
  std::map<std::string, std::string> m;
  while (inner.remaining() > 0) {
    auto k = inner.string();
    m[std::move(k)] = inner.string();
  }
  return m;
}

std::map<std::uint16_t, std::uint64_t> Cursor::count_map() {
  const auto length = get<std::uint32_t>();
  Cursor inner(take(length), base_ + pos_ - length, context_);
  std::map<std::uint16_t, std::uint64_t> m;
  while (inner.remaining() > 0) {
    const auto k = inner.get<std::uint16_t>();
    m[k] = inner.get<std::uint64_t>();
  }
  return m;
}

void Cursor::fail(const std::string& what) const {
  throw FormatError(context_ + " (byte " + std::to_string(base_ + pos_) + "): " + what, base_ + pos_);
}

Schema parse_schema(Cursor& c) {
  Schema s;
  s.id = c.get<std::uint16_t>();
  s.name = c.string();
  s.encoding = c.string();
  s.data = c.string();
  return s;
}

Channel parse_channel(Cursor& c) {
  Channel ch;
  ch.id = c.get<std::uint16_t>();
  ch.schema_id = c.get<std::uint16_t>();
  ch.topic = c.string();
  ch.message_encoding = c.string();
  ch.metadata = c.string_map();
  return ch;
}

MessageHeader parse_message_header(std::span<const std::byte> body) {
  MessageHeader h{};
  const std::byte* p = body.data();
  std::memcpy(&h.channel_id, p, 2);
  std::memcpy(&h.sequence, p + 2, 4);
  std::memcpy(&h.log_time, p + 6, 8);
  std::memcpy(&h.publish_time, p + 14, 8);
  return h;
}

ChunkHeader parse_chunk(Cursor& c) {
  ChunkHeader h;
  h.message_start_time = c.get<std::uint64_t>();
  h.message_end_time = c.get<std::uint64_t>();
  h.uncompressed_size = c.get<std::uint64_t>();
  h.uncompressed_crc = c.get<std::uint32_t>();
  h.compression = c.string();
  h.records = c.take(c.get<std::uint64_t>());
  return h;
}

RecordAt record_at(std::span<const std::byte> data, std::uint64_t offset) {
  RecordAt r{};
  r.offset = offset;
  if (offset >= data.size()) {
    r.state = RecordAt::State::End;
    return r;
  }
  const std::uint64_t left = data.size() - offset;
  if (left < kRecordPrefix) {
    r.state = RecordAt::State::Truncated;
    return r;
  }
  r.opcode = static_cast<std::uint8_t>(data[offset]);
  std::memcpy(&r.declared, data.data() + offset + 1, sizeof r.declared);
  if (r.declared > left - kRecordPrefix) {
    r.state = RecordAt::State::Truncated;
    return r;
  }
  r.state = RecordAt::State::Complete;
  r.body = data.subspan(offset + kRecordPrefix, r.declared);
  r.next = offset + kRecordPrefix + r.declared;
  return r;
}

}  // namespace mitori::mcap::wire
