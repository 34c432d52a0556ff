#include "bag_info.hpp"
#include "units.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <ctime>
#include <iomanip>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "mitori/mcap/reader.hpp"

namespace mitori::tools {

namespace {

using nlohmann::json;

constexpr std::string_view kLossRecord = "mitori.loss";

std::string iso_time(std::uint64_t ns) {
  const auto secs = static_cast<std::time_t>(ns / 1'000'000'000u);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%09lluZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<unsigned long long>(ns % 1'000'000'000u));
  return buf;
}

struct Codec {
  std::uint64_t chunks = 0, compressed = 0, uncompressed = 0;
  double ratio() const {
    return compressed == 0 ? 1.0 : static_cast<double>(uncompressed) / static_cast<double>(compressed);
  }
};

struct Row {
  std::uint16_t id;
  std::string topic, schema, message_encoding;
  std::uint64_t count;
  double active_s;  // from the first to the last chunk holding the channel (the file's span without chunks)
  double rate_hz;   // count over active_s: a topic that ran for a while is not diluted by the file
  std::optional<std::uint64_t> lost;      // the recorder's count (record.cpp), when it wrote one
  std::uint64_t missed_before_match = 0;  // sent before the recorder matched the writer: not loss
};

struct Summary {
  std::string profile, library;
  bool indexed;
  std::string scan_problem;
  std::uint64_t size, messages, chunks, start, end;
  double duration_s;
  std::map<std::string, Codec> codecs;
  std::vector<Row> rows;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata;
  std::map<std::string, std::string> loss;  // the recorder's mitori.loss record, "<topic>.<counter>"
};

Summary summarize(const mcap::Reader& r) {
  Summary s;
  s.profile = r.header_profile();
  s.library = r.header_library();
  s.indexed = r.indexed();
  s.scan_problem = r.scan_problem();
  s.size = r.file_size();
  const mcap::Statistics st = r.statistics().value_or(mcap::Statistics{});
  s.messages = st.message_count;
  s.start = st.message_start_time;
  s.end = st.message_end_time;
  s.duration_s = s.messages == 0 ? 0.0 : static_cast<double>(s.end - s.start) * 1e-9;
  const auto chunks = r.chunks();
  s.chunks = chunks.size();
  for (const auto& c : chunks) {
    Codec& k = s.codecs[c.compression.empty() ? "none" : c.compression];
    ++k.chunks;
    k.compressed += c.compressed_size;
    k.uncompressed += c.uncompressed_size;
  }
  s.metadata = r.metadata();
  auto& loss = s.loss;
  for (const auto& [name, values] : s.metadata) {
    if (name == kLossRecord) loss.insert(values.begin(), values.end());
  }
  // Each channel's active span, to the chunks' resolution (a chunk closes at least every
  // --flush seconds of the recorder): no message needs to be read for it.
  std::map<std::uint16_t, std::pair<std::uint64_t, std::uint64_t>> span_of;
  for (const auto& c : chunks)
    for (const auto& [id, n] : c.message_counts) {
      if (n == 0) continue;
      auto [it, fresh] = span_of.try_emplace(id, c.message_start_time, c.message_end_time);
      if (!fresh)
        it->second = {std::min(it->second.first, c.message_start_time),
                      std::max(it->second.second, c.message_end_time)};
    }
  for (const auto& [id, ch] : r.channels()) {
    Row row{id, ch.topic, "", ch.message_encoding, 0, s.duration_s, 0.0, std::nullopt, 0};
    if (auto it = r.schemas().find(ch.schema_id); it != r.schemas().end()) row.schema = it->second.name;
    if (auto it = st.channel_message_counts.find(id); it != st.channel_message_counts.end()) {
      row.count = it->second;
    }
    if (const auto it = span_of.find(id); it != span_of.end())
      row.active_s = static_cast<double>(it->second.second - it->second.first) * 1e-9;
    if (row.active_s > 0) row.rate_hz = static_cast<double>(row.count) / row.active_s;
    auto counter = [&](const char* name) -> std::optional<std::uint64_t> {
      const auto it = loss.find(ch.topic + "." + name);
      std::uint64_t n = 0;
      if (it == loss.end() ||
          std::from_chars(it->second.data(), it->second.data() + it->second.size(), n).ec != std::errc())
        return std::nullopt;
      return n;
    };
    row.lost = counter("lost");
    row.missed_before_match = counter("missed_before_match").value_or(0);
    s.rows.push_back(std::move(row));
  }
  return s;
}

void print_json(const std::filesystem::path& file, const Summary& s, std::ostream& out) {
  json j;
  j["file"] = file.string();
  j["size_bytes"] = s.size;
  j["profile"] = s.profile;
  j["library"] = s.library;
  j["indexed"] = s.indexed;
  if (!s.indexed) j["scan_stopped"] = s.scan_problem;
  j["message_count"] = s.messages;
  j["chunk_count"] = s.chunks;
  j["start_ns"] = s.start;
  j["end_ns"] = s.end;
  j["start"] = iso_time(s.start);
  j["end"] = iso_time(s.end);
  j["duration_s"] = s.duration_s;
  json codecs = json::object();
  for (const auto& [name, c] : s.codecs) {
    codecs[name] = {{"chunks", c.chunks},
                    {"compressed_bytes", c.compressed},
                    {"uncompressed_bytes", c.uncompressed},
                    {"ratio", c.ratio()}};
  }
  j["compression"] = codecs;
  json channels = json::array();
  for (const auto& r : s.rows) {
    json c = {
        {"id", r.id},       {"topic", r.topic},       {"schema", r.schema},  {"message_encoding", r.message_encoding},
        {"count", r.count}, {"active_s", r.active_s}, {"rate_hz", r.rate_hz}};
    if (r.lost) c["lost"] = *r.lost;
    if (r.lost) c["missed_before_match"] = r.missed_before_match;
    channels.push_back(c);
  }
  j["channels"] = channels;
  json metadata = json::array();
  for (const auto& [name, values] : s.metadata) metadata.push_back({{"name", name}, {"values", values}});
  j["metadata"] = metadata;
  out << j.dump(2) << '\n';
}

// The recorder's loss record in a few lines: the total, then each topic that lost samples with
// its other counters (by DDS status, by sequence gaps, duplicates dropped, ...).
// What writers sent before the recorder matched them (they started first): not loss, not in the
// file either.
void print_missed_before_match(const Summary& s, std::ostream& out) {
  std::uint64_t total = 0;
  std::string where;
  for (const auto& r : s.rows) {
    if (r.missed_before_match == 0) continue;
    total += r.missed_before_match;
    where += (where.empty() ? "" : ", ") + r.topic + " " + std::to_string(r.missed_before_match);
  }
  if (total > 0)
    out << "before match: " << total << " sample(s) sent before the recorder matched their writer (" << where << ")\n";
}

void print_loss(const Summary& s, std::ostream& out) {
  bool recorded = false;
  std::uint64_t total = 0;
  std::size_t topics_lost = 0;
  for (const auto& r : s.rows) {
    recorded = recorded || r.lost.has_value();
    if (r.lost && *r.lost > 0) {
      total += *r.lost;
      ++topics_lost;
    }
  }
  if (!recorded) return;
  out << "loss:        ";
  if (total == 0) {
    out << "none (the recorder's count, " << s.rows.size() << " topic(s))\n";
    return;
  }
  out << total << " sample(s) lost on " << topics_lost << " of " << s.rows.size()
      << " topic(s) (the recorder's count)\n";
  for (const auto& r : s.rows) {
    if (!r.lost || *r.lost == 0) continue;
    out << "  " << r.topic << ": " << *r.lost << " lost";
    std::string more;
    const std::string prefix = r.topic + ".";
    for (auto it = s.loss.lower_bound(prefix); it != s.loss.end() && it->first.rfind(prefix, 0) == 0; ++it) {
      const std::string counter = it->first.substr(prefix.size());
      if (counter == "lost" || counter == "received") continue;
      more += (more.empty() ? "" : ", ") + counter + " " + it->second;
    }
    out << (more.empty() ? "" : " (" + more + ")") << '\n';
  }
}

void print_text(const std::filesystem::path& file, const Summary& s, std::ostream& out) {
  out << "file:        " << file.string() << '\n'
      << "size:        " << human_bytes(static_cast<double>(s.size)) << " (" << s.size << " bytes)\n"
      << "profile:     " << (s.profile.empty() ? "(none)" : s.profile) << '\n'
      << "library:     " << s.library << '\n';
  if (s.indexed) {
    out << "indexed:     yes\n";
  } else {
    out << "indexed:     no, " << s.chunks << " complete chunks (" << s.scan_problem << "); run `mitori bag recover "
        << file.string() << "`\n";
  }
  out << "start:       " << iso_time(s.start) << " (" << std::fixed << std::setprecision(9)
      << static_cast<double>(s.start) * 1e-9 << " s)\n"
      << "end:         " << iso_time(s.end) << " (" << static_cast<double>(s.end) * 1e-9 << " s)\n"
      << "duration:    " << std::setprecision(3) << s.duration_s << " s\n"
      << "messages:    " << s.messages << '\n'
      << "chunks:      " << s.chunks << '\n';
  for (const auto& [name, c] : s.codecs) {
    out << "compression: " << name << ": " << c.chunks << " chunks, "
        << human_bytes(static_cast<double>(c.uncompressed)) << " -> " << human_bytes(static_cast<double>(c.compressed))
        << " (ratio " << std::setprecision(2) << c.ratio() << ")\n";
  }
  bool any_lost = false;
  std::size_t topic_w = 5, schema_w = 6, enc_w = 8;
  for (const auto& r : s.rows) {
    any_lost = any_lost || r.lost.has_value();
    topic_w = std::max(topic_w, r.topic.size());
    schema_w = std::max(schema_w, r.schema.size());
    enc_w = std::max(enc_w, r.message_encoding.size());
  }
  out << "channels:\n"
      << std::left << "  " << std::setw(4) << "id" << ' ' << std::setw(static_cast<int>(topic_w)) << "topic" << ' '
      << std::setw(static_cast<int>(schema_w)) << "schema" << ' ' << std::setw(static_cast<int>(enc_w)) << "encoding"
      << std::right << ' ' << std::setw(10) << "count" << ' ' << std::setw(10) << "rate_hz";
  if (any_lost) out << ' ' << std::setw(8) << "lost";
  out << '\n';
  for (const auto& r : s.rows) {
    out << std::left << "  " << std::setw(4) << r.id << ' ' << std::setw(static_cast<int>(topic_w)) << r.topic << ' '
        << std::setw(static_cast<int>(schema_w)) << r.schema << ' ' << std::setw(static_cast<int>(enc_w))
        << r.message_encoding << std::right << ' ' << std::setw(10) << r.count << ' ' << std::setw(10)
        << std::setprecision(2) << r.rate_hz;
    if (any_lost) out << ' ' << std::setw(8) << (r.lost ? std::to_string(*r.lost) : "-");
    out << '\n';
  }
  print_loss(s, out);
  print_missed_before_match(s, out);
  bool header = false;
  for (const auto& [name, values] : s.metadata) {
    if (name == kLossRecord) continue;  // summarised above; whole in --json
    if (!header) out << "metadata:\n";
    header = true;
    out << "  " << name << ":\n";
    for (const auto& [k, v] : values) out << "    " << k << ": " << v << '\n';
  }
}

}  // namespace

int bag_info(const std::filesystem::path& file, bool json, std::ostream& out, std::ostream& err) {
  Summary s;
  try {
    const mcap::Reader reader(file);
    s = summarize(reader);
  } catch (const mcap::FormatError& e) {
    err << "mitori bag info: " << e.what() << "\n(a damaged or unfinished recording: try `mitori bag recover "
        << file.string() << "`)\n";
    return 1;
  } catch (const std::exception& e) {
    err << "mitori bag info: " << e.what() << '\n';
    return 1;
  }
  if (json) {
    print_json(file, s, out);
  } else {
    print_text(file, s, out);
  }
  if (!s.indexed) {
    err << "mitori bag info: " << file.string() << " is not indexed (" << s.chunks
        << " complete chunks); run `mitori bag recover " << file.string() << "`\n";
    return 1;
  }
  return 0;
}

}  // namespace mitori::tools
