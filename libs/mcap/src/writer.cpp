#include "mitori/mcap/writer.hpp"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mitori/mcap/codec.hpp"
#include "mitori/mcap/crc.hpp"
#include "mitori/mcap/wire.hpp"

namespace mitori::mcap {

namespace {

using wire::Buffer;

using Pieces = std::span<const std::span<const std::byte>>;

// A part of one write: its bytes (one span, or the pieces of a lent message) and, when the
// caller already knows it, their CRC (so the data-section CRC of an uncompressed chunk costs a
// crc32_combine, not a second pass).
struct Part {
  std::span<const std::byte> bytes;
  std::optional<std::uint32_t> crc;
  Pieces pieces = {};  // instead of `bytes` when not empty
  std::size_t size() const {
    if (pieces.empty()) return bytes.size();
    std::size_t n = 0;
    for (const auto& p : pieces) n += p.size();
    return n;
  }
};

// A message's bytes the writer refers to instead of copying (uncompressed chunks only): they
// go to writev() straight from the caller's buffers, which `owner` keeps alive until then.
struct Borrowed {
  std::size_t at;  // offset in Impl::chunk the bytes follow
  Pieces pieces;
  std::size_t size;
  std::uint32_t crc;
  std::shared_ptr<const void> owner;
};

struct ChannelState {
  Channel channel;
  bool emitted = false;                                        // its record is in the data section (inside some chunk)
  std::vector<std::pair<std::uint64_t, std::uint64_t>> index;  // open chunk: (log_time, offset)
};

struct MetadataEntry {
  std::uint64_t offset, length;
  std::string name;
};

constexpr std::uint64_t kMaxReserve = 64ull * 1024 * 1024;

}  // namespace

struct Writer::Impl {
  std::string path;
  int fd = -1;
  WriterOptions options;
  std::optional<codec::Compressor> compressor;

  Buffer pending;  // bytes not yet on disk (the magic and header), sent with the next write
  Buffer chunk;    // uncompressed records of the open chunk, except the borrowed bytes
  std::vector<Borrowed> borrowed;
  std::uint64_t borrowed_bytes = 0;
  Buffer compressed;
  Buffer scratch;  // chunk header
  Buffer index;    // MessageIndex records of the chunk being written
  std::uint32_t chunk_crc = 0;
  std::uint64_t chunk_start = UINT64_MAX, chunk_end = 0, chunk_messages = 0;
  std::vector<std::uint16_t> chunk_channels;

  std::vector<Schema> schemas;  // id - 1
  std::vector<bool> schema_emitted;
  std::vector<ChannelState> channels;  // id - 1

  std::uint64_t offset = 0;  // bytes on disk, all of them complete records
  std::uint32_t data_crc = 0;
  Statistics stats;
  std::vector<ChunkInfo> chunk_index;
  std::vector<MetadataEntry> metadata_index;

  bool closed = false;
  bool failed = false;
  IoStatus error;
  IoStatus close_status;

  std::vector<Part> chunk_parts;  // write_chunk()'s, kept for its capacity
  std::vector<Part> all;
  std::vector<iovec> iov;

  bool write_out(std::span<const Part> parts);
  bool write_out(std::initializer_list<Part> parts) { return write_out(std::span(parts.begin(), parts.size())); }
  void fail(int err);
  IoStatus write_chunk();
  IoStatus finish();
  std::uint64_t chunk_size() const { return chunk.size() + borrowed_bytes; }
  void append_to_chunk(std::span<const std::byte> b, std::optional<std::uint32_t> crc = std::nullopt) {
    chunk.insert(chunk.end(), b.begin(), b.end());
    chunk_crc = crc ? crc32_combine(chunk_crc, *crc, b.size()) : crc32(b, chunk_crc);
  }
  void borrow_into_chunk(Pieces pieces, std::size_t size, std::uint32_t crc, std::shared_ptr<const void> owner) {
    borrowed.push_back({chunk.size(), pieces, size, crc, std::move(owner)});
    borrowed_bytes += size;
    chunk_crc = crc32_combine(chunk_crc, crc, size);
  }
  void release_chunk() {
    chunk.clear();
    borrowed.clear();  // the owners go: the caller's buffers are free
    borrowed_bytes = 0;
  }
};

void Writer::Impl::fail(int err) {
  failed = true;
  error = {false,
           "write to " + path + " failed: " + std::strerror(err) + " (after " + std::to_string(offset) + " bytes)"};
  // Cut a partial record off so the file ends on a record boundary (and frees the space).
  const int cut = ::ftruncate(fd, static_cast<off_t>(offset));
  const off_t seek = ::lseek(fd, static_cast<off_t>(offset), SEEK_SET);
  static_cast<void>(cut);
  static_cast<void>(seek);
}

bool Writer::Impl::write_out(std::span<const Part> parts) {
  all.clear();
  if (!pending.empty()) all.push_back({pending, std::nullopt});
  for (const Part& p : parts) {
    if (!p.bytes.empty() || !p.pieces.empty()) all.push_back(p);
  }
  iov.clear();
  for (const Part& p : all) {
    if (p.pieces.empty()) {
      iov.push_back({const_cast<std::byte*>(p.bytes.data()), p.bytes.size()});
      continue;
    }
    for (const auto& piece : p.pieces) {
      if (!piece.empty()) iov.push_back({const_cast<std::byte*>(piece.data()), piece.size()});
    }
  }
  const std::size_t n = iov.size();
  std::size_t first = 0;
  std::uint64_t done = 0;
  while (first < n) {
    const int count = static_cast<int>(std::min<std::size_t>(n - first, IOV_MAX));
    const ssize_t w = ::writev(fd, iov.data() + first, count);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail(errno);
      return false;
    }
    if (w == 0) {
      fail(EIO);
      return false;
    }
    auto left = static_cast<std::size_t>(w);
    done += left;
    while (first < n && left >= iov[first].iov_len) {
      left -= iov[first].iov_len;
      ++first;
    }
    if (first < n) {
      iov[first].iov_base = static_cast<std::byte*>(iov[first].iov_base) + left;
      iov[first].iov_len -= left;
    }
  }
  for (const Part& p : all) {
    if (p.crc) {
      data_crc = crc32_combine(data_crc, *p.crc, p.size());
    } else {
      data_crc = p.pieces.empty() ? crc32(p.bytes, data_crc) : crc32_pieces(p.pieces, data_crc);
    }
  }
  offset += done;
  pending.clear();
  return true;
}

IoStatus Writer::Impl::write_chunk() {
  if (chunk_messages == 0) return {};
  std::span<const std::byte> records = chunk;
  std::optional<std::uint32_t> records_crc = chunk_crc;
  const std::uint64_t uncompressed = chunk_size();
  std::uint64_t records_size = uncompressed;
  if (compressor) {
    const std::size_t n = compressor->compress(chunk, compressed);  // may grow `compressed`
    records = std::span<const std::byte>(compressed).first(n);
    records_size = n;
    records_crc.reset();
  }
  const std::string_view codec_name = compression_name(options.compression);
  scratch.clear();
  const auto at = wire::begin_record(scratch, wire::kChunk);
  wire::put(scratch, chunk_start);
  wire::put(scratch, chunk_end);
  wire::put(scratch, uncompressed);
  wire::put(scratch, chunk_crc);
  wire::put_string(scratch, codec_name);
  wire::put(scratch, records_size);
  wire::finish_record(scratch, at);
  // finish_record measured the header only; the length covers the records too.
  const std::uint64_t body = scratch.size() - wire::kRecordPrefix + records_size;
  std::memcpy(scratch.data() + 1, &body, sizeof body);

  ChunkInfo info;
  info.message_start_time = chunk_start;
  info.message_end_time = chunk_end;
  info.chunk_start_offset = offset + pending.size();
  info.chunk_length = scratch.size() + records_size;
  info.compression = std::string(codec_name);
  info.compressed_size = records_size;
  info.uncompressed_size = uncompressed;

  std::sort(chunk_channels.begin(), chunk_channels.end());
  index.clear();
  const std::uint64_t index_start = info.chunk_start_offset + info.chunk_length;
  for (const std::uint16_t id : chunk_channels) {
    const auto& entries = channels[id - 1u].index;
    info.message_index_offsets[id] = index_start + index.size();
    info.message_counts[id] = entries.size();
    const auto rec = wire::begin_record(index, wire::kMessageIndex);
    wire::put(index, id);
    wire::put(index, static_cast<std::uint32_t>(entries.size() * 16));
    wire::put_raw(index, entries.data(), entries.size() * 16);
    wire::finish_record(index, rec);
  }
  info.message_index_length = index.size();

  auto& parts = chunk_parts;
  parts.clear();
  parts.push_back({scratch, std::nullopt});
  if (borrowed.empty()) {
    parts.push_back({records, records_crc});
  } else {
    // Copied bytes and borrowed ones in the order they were written; only the copied parts
    // (record headers, small messages) are read again for the data section's CRC.
    std::size_t from = 0;
    for (const Borrowed& b : borrowed) {
      parts.push_back({records.subspan(from, b.at - from), std::nullopt});
      parts.push_back({{}, b.crc, b.pieces});
      from = b.at;
    }
    parts.push_back({records.subspan(from), std::nullopt});
  }
  parts.push_back({index, std::nullopt});
  const bool written = write_out(parts);
  release_chunk();
  if (!written) return error;
  for (const std::uint16_t id : chunk_channels) {
    auto& entries = channels[id - 1u].index;
    stats.channel_message_counts[id] += entries.size();
    entries.clear();
  }
  if (stats.chunk_count == 0 || chunk_start < stats.message_start_time) {
    stats.message_start_time = chunk_start;
  }
  stats.message_end_time = std::max(stats.message_end_time, chunk_end);
  stats.message_count += chunk_messages;
  ++stats.chunk_count;
  chunk_index.push_back(std::move(info));

  chunk_channels.clear();
  chunk_crc = 0;
  chunk_start = UINT64_MAX;
  chunk_end = 0;
  chunk_messages = 0;
  return {};
}

IoStatus Writer::Impl::finish() {
  const std::uint32_t section_crc = crc32(pending, data_crc);
  Buffer tail;
  const auto de = wire::begin_record(tail, wire::kDataEnd);
  wire::put(tail, section_crc);
  wire::finish_record(tail, de);

  const std::uint64_t summary_start = offset + pending.size() + tail.size();
  const std::size_t summary_at = tail.size();
  struct Group {
    wire::Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](wire::Op op, auto&& body) {
    const std::size_t from = tail.size();
    body();
    if (tail.size() > from) {
      groups.push_back({op, summary_start + (from - summary_at), tail.size() - from});
    }
  };
  group(wire::kSchema, [&] {
    for (const auto& s : schemas) wire::put_schema(tail, s);
  });
  group(wire::kChannel, [&] {
    for (const auto& c : channels) wire::put_channel(tail, c.channel);
  });
  group(wire::kStatistics, [&] {
    const auto at = wire::begin_record(tail, wire::kStatistics);
    wire::put(tail, stats.message_count);
    wire::put(tail, static_cast<std::uint16_t>(schemas.size()));
    wire::put(tail, static_cast<std::uint32_t>(channels.size()));
    wire::put(tail, std::uint32_t{0});  // attachments
    wire::put(tail, static_cast<std::uint32_t>(metadata_index.size()));
    wire::put(tail, stats.chunk_count);
    wire::put(tail, stats.message_start_time);
    wire::put(tail, stats.message_end_time);
    wire::put_count_map(tail, stats.channel_message_counts);
    wire::finish_record(tail, at);
  });
  group(wire::kChunkIndex, [&] {
    for (const auto& c : chunk_index) {
      const auto at = wire::begin_record(tail, wire::kChunkIndex);
      wire::put(tail, c.message_start_time);
      wire::put(tail, c.message_end_time);
      wire::put(tail, c.chunk_start_offset);
      wire::put(tail, c.chunk_length);
      wire::put_count_map(tail, c.message_index_offsets);
      wire::put(tail, c.message_index_length);
      wire::put_string(tail, c.compression);
      wire::put(tail, c.compressed_size);
      wire::put(tail, c.uncompressed_size);
      wire::finish_record(tail, at);
    }
  });
  group(wire::kMetadataIndex, [&] {
    for (const auto& m : metadata_index) {
      const auto at = wire::begin_record(tail, wire::kMetadataIndex);
      wire::put(tail, m.offset);
      wire::put(tail, m.length);
      wire::put_string(tail, m.name);
      wire::finish_record(tail, at);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + (tail.size() - summary_at);
  for (const auto& g : groups) {
    const auto at = wire::begin_record(tail, wire::kSummaryOffset);
    wire::put(tail, static_cast<std::uint8_t>(g.op));
    wire::put(tail, g.start);
    wire::put(tail, g.length);
    wire::finish_record(tail, at);
  }
  // The summary CRC covers the footer's own opcode, length and offsets, so they go down first.
  wire::put(tail, static_cast<std::uint8_t>(wire::kFooter));
  wire::put(tail, static_cast<std::uint64_t>(wire::kFooterBody));
  wire::put(tail, summary_start);
  wire::put(tail, summary_offset_start);
  const std::uint32_t summary_crc = crc32(std::span<const std::byte>(tail).subspan(summary_at));
  wire::put(tail, summary_crc);
  wire::put_raw(tail, wire::kMagic, wire::kMagicSize);

  const bool was_failed = failed;
  if (!write_out({{tail, std::nullopt}})) return error;
  return was_failed ? error : IoStatus{};
}

Writer::Writer(const std::filesystem::path& path, WriterOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->path = path.string();
  impl_->options = std::move(options);
  impl_->fd = ::open(impl_->path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (impl_->fd < 0) {
    throw std::runtime_error("cannot create " + impl_->path + ": " + std::strerror(errno));
  }
  if (impl_->options.compression != Compression::None) {
    impl_->compressor.emplace(impl_->options.compression, impl_->options.compression_level);
  }
  impl_->chunk.reserve(static_cast<std::size_t>(std::min(impl_->options.chunk_size + 64 * 1024, kMaxReserve)));
  wire::put_raw(impl_->pending, wire::kMagic, wire::kMagicSize);
  const auto at = wire::begin_record(impl_->pending, wire::kHeader);
  wire::put_string(impl_->pending, impl_->options.profile);
  wire::put_string(impl_->pending, impl_->options.library);
  wire::finish_record(impl_->pending, at);
}

Writer::~Writer() {
  if (!impl_ || impl_->closed) return;  // a closed writer's errors were returned already
  const IoStatus s = close();
  if (!s) std::cerr << "mitori::mcap::Writer: " << s.error << '\n';
}

Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&& other) noexcept {
  if (this != &other) {
    if (impl_) close();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

std::uint16_t Writer::add_schema(std::string name, std::string encoding, std::string data) {
  auto& im = *impl_;
  if (im.schemas.size() >= UINT16_MAX) throw std::length_error("too many MCAP schemas");
  const auto id = static_cast<std::uint16_t>(im.schemas.size() + 1);
  im.schemas.push_back({id, std::move(name), std::move(encoding), std::move(data)});
  im.schema_emitted.push_back(false);
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic, std::string message_encoding,
                                  std::map<std::string, std::string> metadata) {
  auto& im = *impl_;
  if (schema_id > im.schemas.size()) {
    throw std::invalid_argument("add_channel(" + topic + "): unknown schema id " + std::to_string(schema_id));
  }
  if (im.channels.size() >= UINT16_MAX) throw std::length_error("too many MCAP channels");
  const auto id = static_cast<std::uint16_t>(im.channels.size() + 1);
  ChannelState cs;
  cs.channel = {id, schema_id, std::move(topic), std::move(message_encoding), std::move(metadata)};
  im.channels.push_back(std::move(cs));
  return id;
}

IoStatus Writer::write(const Message& m) { return write(m, nullptr, std::nullopt); }

IoStatus Writer::write(const Message& m, std::shared_ptr<const void> owner, std::optional<std::uint32_t> data_crc) {
  return write(m, Pieces(&m.data, 1), std::move(owner), data_crc);
}

IoStatus Writer::write(const Message& m, std::span<const std::span<const std::byte>> pieces,
                       std::shared_ptr<const void> owner, std::optional<std::uint32_t> data_crc) {
  auto& im = *impl_;
  if (im.failed) return im.error;
  if (im.closed) return {false, "write to " + im.path + " after close"};
  if (m.channel_id == 0 || m.channel_id > im.channels.size()) {
    throw std::invalid_argument("Writer::write: unknown channel id " + std::to_string(m.channel_id));
  }
  ChannelState& cs = im.channels[m.channel_id - 1u];
  if (!cs.emitted) {
    // Schema and channel go into the chunk that carries the channel's first message, so a
    // streaming reader (and recovery) meets them before the messages.
    Buffer rec;
    const std::uint16_t sid = cs.channel.schema_id;
    if (sid != 0 && !im.schema_emitted[sid - 1u]) {
      wire::put_schema(rec, im.schemas[sid - 1u]);
      im.schema_emitted[sid - 1u] = true;
    }
    wire::put_channel(rec, cs.channel);
    im.append_to_chunk(rec);
    cs.emitted = true;
  }
  const std::uint64_t record_offset = im.chunk_size();
  std::byte head[wire::kRecordPrefix + wire::kMessageHeaderSize];
  head[0] = std::byte{wire::kMessage};
  std::size_t data_size = 0;
  for (const auto& p : pieces) data_size += p.size();
  const std::uint64_t length = wire::kMessageHeaderSize + data_size;
  std::memcpy(head + 1, &length, 8);
  std::memcpy(head + 9, &m.channel_id, 2);
  std::memcpy(head + 11, &m.sequence, 4);
  std::memcpy(head + 15, &m.log_time, 8);
  std::memcpy(head + 23, &m.publish_time, 8);
  im.append_to_chunk(head);
  const bool borrow = owner && !im.compressor && data_size >= kLendMinBytes;
  if (borrow) {
    im.borrow_into_chunk(pieces, data_size, data_crc ? *data_crc : crc32_pieces(pieces), std::move(owner));
  } else if (pieces.size() == 1) {
    im.append_to_chunk(pieces[0], data_crc);
  } else {
    for (const auto& p : pieces) im.append_to_chunk(p);
  }
  if (cs.index.empty()) im.chunk_channels.push_back(m.channel_id);
  cs.index.emplace_back(m.log_time, record_offset);
  im.chunk_start = std::min(im.chunk_start, m.log_time);
  im.chunk_end = std::max(im.chunk_end, m.log_time);
  ++im.chunk_messages;
  // A lent buffer is written at once: held for a whole chunk, a recorder's frames would cycle
  // through several MB of cold memory instead of a few warm buffers (measured ~10 % slower).
  if (borrow || im.chunk_size() >= im.options.chunk_size) return im.write_chunk();
  return {};
}

IoStatus Writer::add_metadata(std::string name, std::map<std::string, std::string> values) {
  auto& im = *impl_;
  if (im.failed) return im.error;
  if (im.closed) return {false, "add_metadata to " + im.path + " after close"};
  Buffer rec;
  const auto at = wire::begin_record(rec, wire::kMetadata);
  wire::put_string(rec, name);
  wire::put_string_map(rec, values);
  wire::finish_record(rec, at);
  const std::uint64_t rec_offset = im.offset + im.pending.size();
  if (!im.write_out({{rec, std::nullopt}})) return im.error;
  im.metadata_index.push_back({rec_offset, rec.size(), std::move(name)});
  return {};
}

IoStatus Writer::flush_chunk() {
  auto& im = *impl_;
  if (im.failed) return im.error;
  if (im.closed) return {};
  return im.write_chunk();
}

IoStatus Writer::close() {
  auto& im = *impl_;
  if (im.closed) return im.close_status;
  IoStatus s = im.failed ? im.error : im.write_chunk();
  im.release_chunk();
  // Even after a failed chunk the summary is worth a try: the cut freed that chunk's space.
  const IoStatus f = im.finish();
  if (s && !f) s = f;
  if (::close(im.fd) != 0 && s) {
    s = {false, "close of " + im.path + " failed: " + std::strerror(errno)};
  }
  im.fd = -1;
  im.closed = true;
  im.close_status = s;
  return s;
}

std::uint64_t Writer::bytes_written() const { return impl_->offset; }

std::uint64_t Writer::message_count() const { return impl_->stats.message_count + impl_->chunk_messages; }

}  // namespace mitori::mcap
