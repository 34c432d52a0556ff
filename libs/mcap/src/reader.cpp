#include "mitori/mcap/reader.hpp"

#include <algorithm>
#include <cstring>
#include <queue>

#include "mitori/mcap/chunk.hpp"
#include "mitori/mcap/codec.hpp"
#include "mitori/mcap/crc.hpp"
#include "mitori/mcap/mapped_file.hpp"
#include "mitori/mcap/wire.hpp"

namespace mitori::mcap {

namespace {

using State = wire::RecordAt::State;

std::string at(const std::string& path, std::uint64_t offset) { return path + ": offset " + std::to_string(offset); }

}  // namespace

struct Reader::Impl {
  std::string path;
  MappedFile file;
  std::span<const std::byte> data;
  std::string profile, library;
  std::uint64_t data_start = 0;
  bool indexed = false;
  std::string scan_problem;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::optional<Statistics> stats;
  std::vector<ChunkInfo> chunks;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata;

  explicit Impl(const std::filesystem::path& p) : path(p.string()), file(p), data(file.bytes()) {}

  void open();
  bool read_summary();  // false: the file has no summary to read
  void parse_summary(std::uint64_t from, std::uint64_t to);
  void count_index_entries(ChunkInfo& c) const;
  void scan();
  void scan_chunk(const wire::RecordAt& r, codec::Decompressor& d, std::vector<std::byte>& buf, Statistics& s);
  std::pair<std::string, std::map<std::string, std::string>> parse_metadata(const wire::RecordAt& r) const;
};

void Reader::Impl::open() {
  if (data.size() < wire::kMagicSize || std::memcmp(data.data(), wire::kMagic, wire::kMagicSize) != 0) {
    throw FormatError(path + ": not an MCAP file (no MCAP magic at offset 0)", 0);
  }
  const wire::RecordAt h = wire::record_at(data, wire::kMagicSize);
  if (h.state != State::Complete) {
    throw FormatError(
        at(path, wire::kMagicSize) + ": truncated Header record (file is " + std::to_string(data.size()) + " bytes)",
        wire::kMagicSize);
  }
  if (h.opcode != wire::kHeader) {
    throw FormatError(
        at(path, wire::kMagicSize) + ": expected a Header record, found opcode " + std::to_string(h.opcode),
        wire::kMagicSize);
  }
  wire::Cursor c(h.body, wire::kMagicSize + wire::kRecordPrefix, path + ": Header");
  profile = c.string();
  library = c.string();
  data_start = h.next;
  if (read_summary()) {
    indexed = true;
  } else {
    scan();
  }
}

bool Reader::Impl::read_summary() {
  const std::uint64_t size = data.size();
  if (size < data_start + wire::kFooterRecord + wire::kMagicSize ||
      std::memcmp(data.data() + size - wire::kMagicSize, wire::kMagic, wire::kMagicSize) != 0) {
    return false;
  }
  const std::uint64_t footer = size - wire::kMagicSize - wire::kFooterRecord;
  const wire::RecordAt f = wire::record_at(data, footer);
  if (f.state != State::Complete || f.opcode != wire::kFooter || f.declared != wire::kFooterBody) {
    throw FormatError(at(path, footer) +
                          ": the file ends in MCAP magic but has no valid Footer "
                          "before it",
                      footer);
  }
  wire::Cursor c(f.body, footer + wire::kRecordPrefix, path + ": Footer");
  const auto summary_start = c.get<std::uint64_t>();
  const auto summary_offset_start = c.get<std::uint64_t>();
  const auto summary_crc = c.get<std::uint32_t>();
  if (summary_start == 0) return false;
  if (summary_start < data_start || summary_start > footer ||
      (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer))) {
    throw FormatError(at(path, footer) + ": Footer points outside the file (summary_start " +
                          std::to_string(summary_start) + ", summary_offset_start " +
                          std::to_string(summary_offset_start) + ")",
                      footer);
  }
  if (summary_crc != 0) {
    const std::uint64_t end = footer + wire::kRecordPrefix + 16;
    const std::uint32_t crc = crc32(data.subspan(summary_start, end - summary_start));
    if (crc != summary_crc) {
      throw FormatError(at(path, summary_start) + ": summary CRC mismatch", summary_start);
    }
  }
  parse_summary(summary_start, summary_offset_start != 0 ? summary_offset_start : footer);
  return true;
}

void Reader::Impl::parse_summary(std::uint64_t from, std::uint64_t to) {
  const auto section = data.first(to);
  for (std::uint64_t pos = from; pos < to;) {
    const wire::RecordAt r = wire::record_at(section, pos);
    if (r.state != State::Complete) {
      throw FormatError(at(path, pos) + ": truncated record in the summary", pos);
    }
    const std::string context = at(path, pos) + ": " + std::string(wire::op_name(r.opcode));
    wire::Cursor c(r.body, pos + wire::kRecordPrefix, context);
    switch (r.opcode) {
      case wire::kSchema: {
        Schema s = wire::parse_schema(c);
        schemas[s.id] = std::move(s);
        break;
      }
      case wire::kChannel: {
        Channel ch = wire::parse_channel(c);
        channels[ch.id] = std::move(ch);
        break;
      }
      case wire::kStatistics: {
        Statistics s;
        s.message_count = c.get<std::uint64_t>();
        s.schema_count = c.get<std::uint16_t>();
        s.channel_count = c.get<std::uint32_t>();
        s.attachment_count = c.get<std::uint32_t>();
        s.metadata_count = c.get<std::uint32_t>();
        s.chunk_count = c.get<std::uint32_t>();
        s.message_start_time = c.get<std::uint64_t>();
        s.message_end_time = c.get<std::uint64_t>();
        s.channel_message_counts = c.count_map();
        stats = std::move(s);
        break;
      }
      case wire::kChunkIndex: {
        ChunkInfo ci;
        ci.message_start_time = c.get<std::uint64_t>();
        ci.message_end_time = c.get<std::uint64_t>();
        ci.chunk_start_offset = c.get<std::uint64_t>();
        ci.chunk_length = c.get<std::uint64_t>();
        ci.message_index_offsets = c.count_map();
        ci.message_index_length = c.get<std::uint64_t>();
        ci.compression = c.string();
        ci.compressed_size = c.get<std::uint64_t>();
        ci.uncompressed_size = c.get<std::uint64_t>();
        if (ci.chunk_start_offset < data_start || ci.chunk_length > from ||
            ci.chunk_start_offset > from - ci.chunk_length) {
          c.fail("chunk at offset " + std::to_string(ci.chunk_start_offset) + " lies outside the data section");
        }
        count_index_entries(ci);
        chunks.push_back(std::move(ci));
        break;
      }
      case wire::kMetadataIndex: {
        const auto offset = c.get<std::uint64_t>();
        const wire::RecordAt m = wire::record_at(data.first(from), offset);
        if (m.state != State::Complete || m.opcode != wire::kMetadata) {
          c.fail("no Metadata record at offset " + std::to_string(offset));
        }
        metadata.push_back(parse_metadata(m));
        break;
      }
      default: break;  // attachments and future records: nothing this reader needs
    }
    pos = r.next;
  }
}

// The MessageIndex records hold 16 bytes per message, so their lengths give the per-channel
// counts without opening the chunk.
void Reader::Impl::count_index_entries(ChunkInfo& ci) const {
  for (const auto& [channel, offset] : ci.message_index_offsets) {
    const wire::RecordAt r = wire::record_at(data, offset);
    if (r.state != State::Complete || r.opcode != wire::kMessageIndex || r.body.size() < 6) continue;
    std::uint32_t length = 0;
    std::memcpy(&length, r.body.data() + 2, sizeof length);
    ci.message_counts[channel] = length / 16;
  }
}

std::pair<std::string, std::map<std::string, std::string>> Reader::Impl::parse_metadata(const wire::RecordAt& r) const {
  wire::Cursor c(r.body, r.offset + wire::kRecordPrefix, at(path, r.offset) + ": Metadata");
  std::string name = c.string();
  return {std::move(name), c.string_map()};
}

void Reader::Impl::scan() {
  codec::Decompressor d;
  std::vector<std::byte> buf;
  Statistics s;
  std::uint64_t pos = data_start;
  for (;;) {
    const wire::RecordAt r = wire::record_at(data, pos);
    if (r.state == State::End) {
      scan_problem = "the file ends at byte " + std::to_string(pos) +
                     " without DataEnd or summary (the recorder did not close it)";
      break;
    }
    if (r.state == State::Truncated) {
      scan_problem =
          "truncated " + (pos + wire::kRecordPrefix <= data.size()
                              ? std::string(wire::op_name(r.opcode)) + " record at offset " + std::to_string(pos) +
                                    " (declares " + std::to_string(r.declared) + " bytes, " +
                                    std::to_string(data.size() - pos - wire::kRecordPrefix) + " left)"
                              : "record at offset " + std::to_string(pos));
      break;
    }
    if (r.opcode == wire::kDataEnd || r.opcode == wire::kFooter) {
      scan_problem = "the data section is complete (" + std::string(wire::op_name(r.opcode)) + " at offset " +
                     std::to_string(pos) + ") but the summary is missing or cut";
      break;
    }
    try {
      const std::string context = at(path, pos) + ": " + std::string(wire::op_name(r.opcode));
      wire::Cursor c(r.body, pos + wire::kRecordPrefix, context);
      if (r.opcode == wire::kChunk) {
        scan_chunk(r, d, buf, s);
      } else if (r.opcode == wire::kSchema) {
        Schema sc = wire::parse_schema(c);
        schemas[sc.id] = std::move(sc);
      } else if (r.opcode == wire::kChannel) {
        Channel ch = wire::parse_channel(c);
        channels[ch.id] = std::move(ch);
      } else if (r.opcode == wire::kMetadata) {
        metadata.push_back(parse_metadata(r));
      }
    } catch (const FormatError& e) {
      scan_problem = e.what();
      break;
    }
    pos = r.next;
  }
  s.schema_count = static_cast<std::uint16_t>(schemas.size());
  s.channel_count = static_cast<std::uint32_t>(channels.size());
  s.metadata_count = static_cast<std::uint32_t>(metadata.size());
  s.chunk_count = static_cast<std::uint32_t>(chunks.size());
  stats = std::move(s);
}

void Reader::Impl::scan_chunk(const wire::RecordAt& r, codec::Decompressor& d, std::vector<std::byte>& buf,
                              Statistics& s) {
  const wire::ChunkHeader h = chunk::open(data, r.offset, path, d, buf, true);
  ChunkInfo ci;
  ci.message_start_time = h.message_start_time;
  ci.message_end_time = h.message_end_time;
  ci.chunk_start_offset = r.offset;
  ci.chunk_length = r.next - r.offset;
  ci.compression = h.compression;
  ci.compressed_size = h.records.size();
  ci.uncompressed_size = h.uncompressed_size;
  // Parse into locals first: a chunk that turns out corrupt must leave no trace.
  std::map<std::uint16_t, Schema> new_schemas;
  std::map<std::uint16_t, Channel> new_channels;
  std::uint64_t first = UINT64_MAX, last = 0;
  chunk::for_each_record(buf, r.offset, path, [&](const wire::RecordAt& rec) {
    if (rec.opcode == wire::kSchema) {
      wire::Cursor c(rec.body, r.offset, path + ": chunk at offset " + std::to_string(r.offset));
      Schema sc = wire::parse_schema(c);
      new_schemas[sc.id] = std::move(sc);
    } else if (rec.opcode == wire::kChannel) {
      wire::Cursor c(rec.body, r.offset, path + ": chunk at offset " + std::to_string(r.offset));
      Channel ch = wire::parse_channel(c);
      new_channels[ch.id] = std::move(ch);
    } else if (rec.opcode == wire::kMessage) {
      if (rec.body.size() < wire::kMessageHeaderSize) chunk::fail(path, r.offset, "short Message record");
      const wire::MessageHeader m = wire::parse_message_header(rec.body);
      ++ci.message_counts[m.channel_id];
      first = std::min(first, m.log_time);
      last = std::max(last, m.log_time);
    }
  });
  schemas.merge(new_schemas);
  channels.merge(new_channels);
  if (!ci.message_counts.empty()) {
    s.message_start_time = s.message_count == 0 ? first : std::min(s.message_start_time, first);
    s.message_end_time = std::max(s.message_end_time, last);
  }
  for (const auto& [id, n] : ci.message_counts) {
    s.channel_message_counts[id] += n;
    s.message_count += n;
  }
  chunks.push_back(std::move(ci));
}

Reader::Reader(const std::filesystem::path& path) : impl_(std::make_unique<Impl>(path)) { impl_->open(); }
Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

bool Reader::indexed() const { return impl_->indexed; }
const std::map<std::uint16_t, Schema>& Reader::schemas() const { return impl_->schemas; }
const std::map<std::uint16_t, Channel>& Reader::channels() const { return impl_->channels; }
std::optional<Statistics> Reader::statistics() const { return impl_->stats; }
std::vector<std::pair<std::string, std::map<std::string, std::string>>> Reader::metadata() const {
  return impl_->metadata;
}
std::vector<ChunkInfo> Reader::chunks() const { return impl_->chunks; }
std::string Reader::header_profile() const { return impl_->profile; }
std::string Reader::header_library() const { return impl_->library; }
std::uint64_t Reader::file_size() const { return impl_->data.size(); }
std::string Reader::scan_problem() const { return impl_->scan_problem; }

namespace {

struct Entry {
  std::uint64_t log_time;
  std::uint64_t offset;  // in the decompressed records: file order within the chunk
};

struct Loaded {
  std::uint64_t chunk_offset = 0;
  std::vector<std::byte> records;
  std::vector<Entry> entries;
  std::size_t next = 0;
};

// Min-heap order: earliest log time, then the earlier chunk in the file.
struct Later {
  bool operator()(const Loaded* a, const Loaded* b) const {
    const auto ta = a->entries[a->next].log_time;
    const auto tb = b->entries[b->next].log_time;
    return ta != tb ? ta > tb : a->chunk_offset > b->chunk_offset;
  }
};

}  // namespace

void Reader::read_messages(const ReadOptions& options,
                           const std::function<bool(const MessageView&)>& on_message) const {
  const Impl& im = *impl_;
  std::set<std::uint16_t> wanted;
  for (const auto& [id, ch] : im.channels) {
    if (options.topics.empty() || options.topics.count(ch.topic) != 0) wanted.insert(id);
  }
  if (wanted.empty()) return;
  std::vector<const ChunkInfo*> todo;
  for (const ChunkInfo& c : im.chunks) {
    if (c.message_end_time < options.start_time || c.message_start_time > options.end_time) continue;
    if (!options.topics.empty() && !c.message_counts.empty() &&
        std::none_of(c.message_counts.begin(), c.message_counts.end(),
                     [&](const auto& kv) { return wanted.count(kv.first) != 0; })) {
      continue;
    }
    todo.push_back(&c);
  }
  std::sort(todo.begin(), todo.end(), [](const ChunkInfo* a, const ChunkInfo* b) {
    return a->message_start_time != b->message_start_time ? a->message_start_time < b->message_start_time
                                                          : a->chunk_start_offset < b->chunk_start_offset;
  });

  codec::Decompressor d;
  std::vector<std::unique_ptr<Loaded>> spare;  // buffers of finished chunks, reused
  std::vector<std::unique_ptr<Loaded>> live;
  std::priority_queue<Loaded*, std::vector<Loaded*>, Later> heap;
  auto load = [&](const ChunkInfo& info) {
    std::unique_ptr<Loaded> l;
    if (spare.empty()) {
      l = std::make_unique<Loaded>();
    } else {
      l = std::move(spare.back());
      spare.pop_back();
    }
    l->chunk_offset = info.chunk_start_offset;
    l->entries.clear();
    l->next = 0;
    chunk::open(im.data, info.chunk_start_offset, im.path, d, l->records, options.validate_crcs);
    chunk::for_each_record(l->records, info.chunk_start_offset, im.path, [&](const wire::RecordAt& r) {
      if (r.opcode != wire::kMessage) return;
      if (r.body.size() < wire::kMessageHeaderSize) {
        chunk::fail(im.path, info.chunk_start_offset, "short Message record");
      }
      const wire::MessageHeader h = wire::parse_message_header(r.body);
      if (h.log_time < options.start_time || h.log_time > options.end_time) return;
      if (wanted.count(h.channel_id) == 0) {
        if (im.channels.count(h.channel_id) == 0) {
          chunk::fail(im.path, info.chunk_start_offset, "message on unknown channel " + std::to_string(h.channel_id));
        }
        return;
      }
      l->entries.push_back({h.log_time, r.offset});
    });
    if (l->entries.empty()) {
      spare.push_back(std::move(l));
      return;
    }
    std::stable_sort(l->entries.begin(), l->entries.end(),
                     [](const Entry& a, const Entry& b) { return a.log_time < b.log_time; });
    heap.push(l.get());
    live.push_back(std::move(l));
  };

  std::size_t next_chunk = 0;
  for (;;) {
    while (next_chunk < todo.size() &&
           (heap.empty() || todo[next_chunk]->message_start_time <= heap.top()->entries[heap.top()->next].log_time)) {
      load(*todo[next_chunk++]);
    }
    if (heap.empty()) break;
    Loaded* l = heap.top();
    heap.pop();
    const Entry& e = l->entries[l->next++];
    const auto body = std::span<const std::byte>(l->records).subspan(e.offset + wire::kRecordPrefix);
    std::uint64_t length = 0;
    std::memcpy(&length, l->records.data() + e.offset + 1, sizeof length);
    const wire::MessageHeader h = wire::parse_message_header(body);
    MessageView v;
    v.channel = &im.channels.at(h.channel_id);
    v.sequence = h.sequence;
    v.log_time = h.log_time;
    v.publish_time = h.publish_time;
    v.data = body.subspan(wire::kMessageHeaderSize, length - wire::kMessageHeaderSize);
    if (!on_message(v)) return;
    if (l->next < l->entries.size()) {
      heap.push(l);
    } else {
      auto it = std::find_if(live.begin(), live.end(), [&](const auto& p) { return p.get() == l; });
      spare.push_back(std::move(*it));
      live.erase(it);
    }
  }
}

}  // namespace mitori::mcap
