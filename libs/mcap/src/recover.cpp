#include "mitori/mcap/recover.hpp"

#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "mitori/mcap/chunk.hpp"
#include "mitori/mcap/codec.hpp"
#include "mitori/mcap/mapped_file.hpp"
#include "mitori/mcap/wire.hpp"
#include "mitori/mcap/writer.hpp"

namespace mitori::mcap {

namespace {

using State = wire::RecordAt::State;

// Old ids to the output's ids; schemas and channels are registered with the writer the first
// time a complete record defines them.
class IdMap {
 public:
  explicit IdMap(Writer& w) : w_(w) {}

  void schema(Schema s) {
    if (schemas_.count(s.id) != 0) return;
    schemas_[s.id] = w_.add_schema(std::move(s.name), std::move(s.encoding), std::move(s.data));
  }
  // False if the channel names a schema the file never defined.
  bool channel(Channel c) {
    if (channels_.count(c.id) != 0) return true;
    std::uint16_t sid = 0;
    if (c.schema_id != 0) {
      auto it = schemas_.find(c.schema_id);
      if (it == schemas_.end()) return false;
      sid = it->second;
    }
    channels_[c.id] = w_.add_channel(sid, std::move(c.topic), std::move(c.message_encoding), std::move(c.metadata));
    return true;
  }
  bool knows_channel(std::uint16_t id) const { return channels_.count(id) != 0; }
  std::uint16_t channel_id(std::uint16_t old) const { return channels_.at(old); }

 private:
  Writer& w_;
  std::map<std::uint16_t, std::uint16_t> schemas_, channels_;
};

void check(const IoStatus& s) {
  if (!s) throw std::runtime_error(s.error);
}

Message message_of(const wire::RecordAt& r, std::uint16_t channel_id) {
  const wire::MessageHeader h = wire::parse_message_header(r.body);
  return {channel_id, h.sequence, h.log_time, h.publish_time, r.body.subspan(wire::kMessageHeaderSize)};
}

}  // namespace

RecoverReport recover(const std::filesystem::path& in, const std::filesystem::path& out, WriterOptions options) {
  const std::string path = in.string();
  const MappedFile file(in);
  const auto data = file.bytes();
  if (data.size() < wire::kMagicSize || std::memcmp(data.data(), wire::kMagic, wire::kMagicSize) != 0) {
    throw FormatError(path + ": not an MCAP file (no MCAP magic at offset 0)", 0);
  }
  const wire::RecordAt h = wire::record_at(data, wire::kMagicSize);
  if (h.state != State::Complete || h.opcode != wire::kHeader) {
    throw FormatError(path + ": offset 8: no complete Header record, nothing to recover", wire::kMagicSize);
  }
  wire::Cursor hc(h.body, wire::kMagicSize + wire::kRecordPrefix, path + ": Header");
  std::string profile = hc.string();
  if (options.profile.empty()) options.profile = std::move(profile);

  RecoverReport report;
  Writer writer(out, options);
  IdMap ids(writer);
  codec::Decompressor d;
  std::vector<std::byte> buf;
  std::vector<Schema> chunk_schemas;
  std::vector<Channel> chunk_channels;
  std::uint64_t pos = h.next;
  for (;;) {
    const wire::RecordAt r = wire::record_at(data, pos);
    if (r.state == State::End) {
      report.stopped_because = "the file ends at byte " + std::to_string(pos) + " without a DataEnd record";
      break;
    }
    if (r.state == State::Truncated) {
      report.stopped_because = "truncated record at offset " + std::to_string(pos);
      if (pos + wire::kRecordPrefix <= data.size()) {
        report.stopped_because += " (" + std::string(wire::op_name(r.opcode)) + ", declares " +
                                  std::to_string(r.declared) + " bytes, " +
                                  std::to_string(data.size() - pos - wire::kRecordPrefix) + " left)";
      }
      break;
    }
    if (r.opcode == wire::kDataEnd || r.opcode == wire::kFooter) {
      report.was_complete =
          data.size() >= r.next + wire::kMagicSize &&
          std::memcmp(data.data() + data.size() - wire::kMagicSize, wire::kMagic, wire::kMagicSize) == 0;
      if (!report.was_complete) {
        report.stopped_because = "the data section is complete but the summary after offset " + std::to_string(r.next) +
                                 " is missing or cut";
      }
      pos = data.size();
      break;
    }
    try {
      const std::string context = path + ": offset " + std::to_string(pos);
      wire::Cursor c(r.body, pos + wire::kRecordPrefix, context);
      switch (r.opcode) {
        case wire::kSchema: ids.schema(wire::parse_schema(c)); break;
        case wire::kChannel:
          if (!ids.channel(wire::parse_channel(c))) c.fail("channel on an undefined schema");
          break;
        case wire::kMetadata: {
          std::string name = c.string();
          check(writer.add_metadata(std::move(name), c.string_map()));
          break;
        }
        case wire::kMessage: {
          if (r.body.size() < wire::kMessageHeaderSize) c.fail("short Message record");
          const auto old = wire::parse_message_header(r.body).channel_id;
          if (!ids.knows_channel(old)) c.fail("message on an undefined channel");
          check(writer.write(message_of(r, ids.channel_id(old))));
          ++report.messages_recovered;
          break;
        }
        case wire::kChunk: {
          chunk::open(data, pos, path, d, buf, true);
          // Validate the whole chunk before any of it reaches the output.
          chunk_schemas.clear();
          chunk_channels.clear();
          std::map<std::uint16_t, bool> defined;
          chunk::for_each_record(buf, pos, path, [&](const wire::RecordAt& rec) {
            if (rec.opcode == wire::kSchema) {
              wire::Cursor rc(rec.body, pos, context + ": chunk");
              chunk_schemas.push_back(wire::parse_schema(rc));
            } else if (rec.opcode == wire::kChannel) {
              wire::Cursor rc(rec.body, pos, context + ": chunk");
              chunk_channels.push_back(wire::parse_channel(rc));
              defined[chunk_channels.back().id] = true;
            } else if (rec.opcode == wire::kMessage) {
              if (rec.body.size() < wire::kMessageHeaderSize) chunk::fail(path, pos, "short Message record");
              const auto old = wire::parse_message_header(rec.body).channel_id;
              if (!ids.knows_channel(old) && defined.count(old) == 0) {
                chunk::fail(path, pos, "message on an undefined channel " + std::to_string(old));
              }
            }
          });
          for (auto& s : chunk_schemas) ids.schema(std::move(s));
          for (auto& ch : chunk_channels) {
            if (!ids.channel(std::move(ch))) c.fail("chunk defines a channel on an undefined schema");
          }
          chunk::for_each_record(buf, pos, path, [&](const wire::RecordAt& rec) {
            if (rec.opcode != wire::kMessage) return;
            const auto old = wire::parse_message_header(rec.body).channel_id;
            check(writer.write(message_of(rec, ids.channel_id(old))));
            ++report.messages_recovered;
          });
          ++report.chunks_recovered;
          break;
        }
        default: break;  // message indexes are rebuilt; attachments are not carried over
      }
    } catch (const FormatError& e) {
      report.stopped_because = e.what();
      break;
    }
    pos = r.next;
  }
  report.bytes_dropped = data.size() - pos;
  check(writer.close());
  return report;
}

}  // namespace mitori::mcap
