// mitori::mcap: what the writer puts down, the reader gives back, in log-time order, with the
// summary (statistics, chunk indexes, metadata) telling the truth about the data.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mitori/mcap/crc.hpp"
#include "mitori/mcap/mcap.hpp"
#include "support/scratch_dir.hpp"

namespace mitori::mcap {
namespace {

namespace fs = std::filesystem;

class McapRoundTrip : public ::testing::Test {
 protected:
  fs::path file(const std::string& name) const { return dir_ / name; }
  testing::ScratchDir scratch_{"mcap_rt"};
  const fs::path& dir_ = scratch_.path();
};

std::vector<std::byte> payload(std::size_t size, std::uint32_t seed) {
  std::vector<std::byte> b(size);
  std::uint32_t x = seed * 2654435761u + 1;
  for (std::size_t i = 0; i < size; ++i) {
    x = x * 1103515245u + 12345u;
    // Mostly repetitive, like image rows, so compression has something to do.
    b[i] = static_cast<std::byte>((i % 64 < 48) ? (i / 64) & 0xff : (x >> 24));
  }
  return b;
}

struct Got {
  std::string topic;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::vector<std::byte> data;
};

std::vector<Got> read_all(const Reader& r, Reader::ReadOptions o = {}) {
  std::vector<Got> got;
  r.read_messages(o, [&](const MessageView& v) {
    got.push_back({v.channel->topic, v.sequence, v.log_time, v.publish_time,
                   std::vector<std::byte>(v.data.begin(), v.data.end())});
    return true;
  });
  return got;
}

class PerCompression : public McapRoundTrip, public ::testing::WithParamInterface<Compression> {};

TEST_P(PerCompression, MessagesSchemasChannelsAndSummaryRoundTrip) {
  const auto path = file("rt.mcap");
  WriterOptions o;
  o.compression = GetParam();
  o.chunk_size = 64 * 1024;
  o.profile = "ros2";
  {
    Writer w(path, o);
    const auto s1 = w.add_schema("mitori_msgs/msg/Frame", "ros2msg", "uint32 id\nuint8[] pixels");
    const auto s2 = w.add_schema("mitori_msgs/msg/Pose", "ros2msg", "float64 x");
    const auto c1 = w.add_channel(s1, "/camera/frame", "cdr", {{"qos", "reliable"}});
    const auto c2 = w.add_channel(s2, "/robot/pose", "cdr", {});
    const auto c3 = w.add_channel(s2, "/never/used", "cdr", {});
    EXPECT_EQ(s1, 1);
    EXPECT_EQ(c1, 1);
    EXPECT_EQ(c3, 3);
    for (std::uint32_t i = 0; i < 200; ++i) {
      const auto data = payload(i % 2 == 0 ? 3000 + i : 17, i);
      const Message m{i % 2 == 0 ? c1 : c2, i, 1'000'000'000ull + i * 1000, 5 + i, data};
      ASSERT_TRUE(w.write(m)) << i;
    }
    ASSERT_TRUE(w.add_metadata("mitori.loss", {{"/camera/frame.lost", "3"}}));
    ASSERT_TRUE(w.add_metadata("run", {{"operator", "ada"}}));
    EXPECT_EQ(w.message_count(), 200u);
    ASSERT_TRUE(w.close());
    ASSERT_TRUE(w.close());  // idempotent
    EXPECT_EQ(w.bytes_written(), fs::file_size(path));
  }
  const Reader r(path);
  EXPECT_TRUE(r.indexed());
  EXPECT_EQ(r.header_profile(), "ros2");
  EXPECT_EQ(r.header_library(), "mitori");
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schemas().at(1).data, "uint32 id\nuint8[] pixels");
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channels().at(1).metadata.at("qos"), "reliable");
  EXPECT_EQ(r.channels().at(2).topic, "/robot/pose");

  const auto st = r.statistics();
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->message_count, 200u);
  EXPECT_EQ(st->schema_count, 2);
  EXPECT_EQ(st->channel_count, 3u);
  EXPECT_EQ(st->metadata_count, 2u);
  EXPECT_EQ(st->message_start_time, 1'000'000'000ull);
  EXPECT_EQ(st->message_end_time, 1'000'000'000ull + 199 * 1000);
  EXPECT_EQ(st->channel_message_counts.at(1), 100u);
  EXPECT_EQ(st->channel_message_counts.at(2), 100u);
  EXPECT_EQ(st->channel_message_counts.count(3), 0u);

  const auto chunks = r.chunks();
  EXPECT_GT(chunks.size(), 2u);
  EXPECT_EQ(st->chunk_count, chunks.size());
  std::uint64_t counted = 0;
  for (const auto& c : chunks) {
    EXPECT_EQ(c.compression, std::string(compression_name(GetParam())));
    EXPECT_LE(c.message_start_time, c.message_end_time);
    EXPECT_GT(c.message_index_length, 0u);
    for (const auto& [ch, n] : c.message_counts) counted += n;
    if (GetParam() == Compression::None) {
      EXPECT_EQ(c.compressed_size, c.uncompressed_size);
    } else {
      EXPECT_LT(c.compressed_size, c.uncompressed_size);
    }
  }
  EXPECT_EQ(counted, 200u);

  const auto md = r.metadata();
  ASSERT_EQ(md.size(), 2u);
  EXPECT_EQ(md[0].first, "mitori.loss");
  EXPECT_EQ(md[0].second.at("/camera/frame.lost"), "3");

  const auto got = read_all(r);
  ASSERT_EQ(got.size(), 200u);
  for (std::uint32_t i = 0; i < 200; ++i) {
    EXPECT_EQ(got[i].sequence, i);
    EXPECT_EQ(got[i].log_time, 1'000'000'000ull + i * 1000);
    EXPECT_EQ(got[i].publish_time, 5u + i);
    EXPECT_EQ(got[i].topic, i % 2 == 0 ? "/camera/frame" : "/robot/pose");
    EXPECT_EQ(got[i].data, payload(i % 2 == 0 ? 3000 + i : 17, i)) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Codecs, PerCompression,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         [](const auto& param_info) {
                           const auto n = compression_name(param_info.param);
                           return n.empty() ? std::string("none") : std::string(n);
                         });

TEST(McapCompression, ParsesCliNamesAndSpellsFileNames) {
  EXPECT_EQ(parse_compression("none"), Compression::None);
  EXPECT_EQ(parse_compression("zstd"), Compression::Zstd);
  EXPECT_EQ(parse_compression("lz4"), Compression::Lz4);
  EXPECT_FALSE(parse_compression("gzip").has_value());
  EXPECT_EQ(compression_name(Compression::None), "");
  EXPECT_EQ(compression_name(Compression::Lz4), "lz4");
}

// Out-of-order stamps (two publishers with skewed clocks) make chunks overlap in time; the
// reader must still merge them in log-time order, ties in file order.
TEST_F(McapRoundTrip, LogTimeOrderWithTiesInFileOrderAcrossOverlappingChunks) {
  const auto path = file("order.mcap");
  WriterOptions o;
  o.chunk_size = 400;  // a handful of messages per chunk
  struct In {
    std::uint32_t seq;
    std::uint64_t t;
  };
  std::vector<In> in;
  std::uint32_t seq = 0;
  for (int round = 0; round < 30; ++round) {
    const auto base = static_cast<std::uint64_t>(round) * 10;
    for (std::uint64_t t : {base + 25, base, base + 5, base + 5, base + 40, base + 5, base + 12}) {
      in.push_back({seq++, t});
    }
  }
  {
    Writer w(path, o);
    const auto s = w.add_schema("S", "jsonschema", "{}");
    const auto a = w.add_channel(s, "/a", "json", {});
    const auto b = w.add_channel(s, "/b", "json", {});
    const std::byte d[20] = {};
    for (const auto& m : in) ASSERT_TRUE(w.write({m.seq % 3 == 0 ? a : b, m.seq, m.t, 0, d}));
    ASSERT_TRUE(w.close());
  }
  const Reader r(path);
  const auto chunks = r.chunks();
  ASSERT_GT(chunks.size(), 10u);
  bool overlap = false;
  for (std::size_t i = 1; i < chunks.size(); ++i) {
    overlap = overlap || chunks[i].message_start_time < chunks[i - 1].message_end_time;
  }
  EXPECT_TRUE(overlap);

  std::vector<In> want = in;
  std::stable_sort(want.begin(), want.end(), [](const In& x, const In& y) { return x.t < y.t; });
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i].log_time, want[i].t) << i;
    EXPECT_EQ(got[i].sequence, want[i].seq) << i;
  }

  // Topic and time filters, and early stop.
  Reader::ReadOptions only_a;
  only_a.topics = {"/a"};
  only_a.start_time = 50;
  only_a.end_time = 120;
  const auto a = read_all(r, only_a);
  std::vector<In> want_a;
  for (const auto& m : want) {
    if (m.seq % 3 == 0 && m.t >= 50 && m.t <= 120) want_a.push_back(m);
  }
  ASSERT_EQ(a.size(), want_a.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].sequence, want_a[i].seq);
  int seen = 0;
  r.read_messages({}, [&](const MessageView&) { return ++seen < 5; });
  EXPECT_EQ(seen, 5);
}

TEST_F(McapRoundTrip, FlushChunkClosesTheChunkNowAndEmptyFileIsValid) {
  const auto path = file("flush.mcap");
  {
    Writer w(path, {});
    const auto c = w.add_channel(0, "/raw", "application/octet-stream", {});
    const std::byte d[4] = {};
    ASSERT_TRUE(w.write({c, 0, 10, 10, d}));
    const auto before = w.bytes_written();
    ASSERT_TRUE(w.flush_chunk());
    EXPECT_GT(w.bytes_written(), before);
    ASSERT_TRUE(w.flush_chunk());  // nothing open: no empty chunk
    ASSERT_TRUE(w.write({c, 1, 20, 20, d}));
  }  // the destructor closes
  const Reader r(path);
  EXPECT_TRUE(r.indexed());
  EXPECT_EQ(r.chunks().size(), 2u);
  EXPECT_EQ(r.channels().at(1).schema_id, 0);
  EXPECT_EQ(read_all(r).size(), 2u);

  const auto empty = file("empty.mcap");
  Writer(empty, {}).close();
  const Reader e(empty);
  EXPECT_TRUE(e.indexed());
  EXPECT_EQ(e.statistics()->message_count, 0u);
  EXPECT_TRUE(read_all(e).empty());
}

TEST_F(McapRoundTrip, UnknownIdsAreProgrammingErrors) {
  Writer w(file("bad.mcap"), {});
  EXPECT_THROW(w.add_channel(7, "/x", "cdr", {}), std::invalid_argument);
  EXPECT_THROW(w.write({3, 0, 0, 0, {}}), std::invalid_argument);
}

TEST_F(McapRoundTrip, CannotCreateNamesThePath) {
  try {
    Writer w(dir_ / "no" / "such" / "dir.mcap", {});
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dir.mcap"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

// 50 MB of 600 KiB camera samples, chunks of 4 MiB: the recorder's real shape.
TEST_F(McapRoundTrip, FiftyMegabytesOf600KiBSamples) {
  for (const Compression c : {Compression::None, Compression::Zstd}) {
    const auto path = file("big.mcap");
    const std::size_t size = 600 * 1024;
    const int count = 85;
    std::vector<std::vector<std::byte>> samples;
    for (std::uint32_t k = 0; k < 3; ++k) samples.push_back(payload(size, k));
    WriterOptions o;
    o.compression = c;
    {
      Writer w(path, o);
      const auto s = w.add_schema("sensor_msgs/msg/Image", "ros2msg", "");
      const auto ch = w.add_channel(s, "/camera/image", "cdr", {});
      for (int i = 0; i < count; ++i) {
        const auto t = static_cast<std::uint64_t>(i) * 33'000'000;
        ASSERT_TRUE(w.write({ch, static_cast<std::uint32_t>(i), t, t, samples[static_cast<std::size_t>(i) % 3]}));
      }
      ASSERT_TRUE(w.close());
    }
    if (c == Compression::None) {
      EXPECT_GT(fs::file_size(path), 50'000'000u);
    }
    const Reader r(path);
    EXPECT_EQ(r.statistics()->message_count, static_cast<std::uint64_t>(count));
    int i = 0;
    r.read_messages({}, [&](const MessageView& v) {
      EXPECT_EQ(v.sequence, static_cast<std::uint32_t>(i));
      EXPECT_EQ(v.data.size(), size);
      EXPECT_EQ(std::memcmp(v.data.data(), samples[static_cast<std::size_t>(i) % 3].data(), size), 0);
      ++i;
      return true;
    });
    EXPECT_EQ(i, count);
    fs::remove(path);
  }
}

// The DataEnd record's CRC against the bytes before it, from the magic on, as the reference
// writers compute it (the reader does not check this one).
bool data_section_crc_matches(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string f((std::istreambuf_iterator<char>(in)), {});
  const auto bytes = std::as_bytes(std::span(f));
  std::uint64_t summary_start = 0;
  std::memcpy(&summary_start, f.data() + f.size() - 8 - 20, 8);  // Footer: start, offsets, crc; magic
  const std::size_t data_end = summary_start - 13;               // DataEnd: prefix + crc
  std::uint32_t stored = 0;
  std::memcpy(&stored, f.data() + data_end + 9, 4);
  return f[data_end] == 0x0F && crc32(bytes.first(data_end)) == stored;
}

// The recorder's way of writing (large messages referenced, not copied, each closing its
// chunk; CRCs computed by the caller) gives back the same messages, passes every CRC check,
// and lets each buffer go as soon as it is written; so does data lent in pieces (the fragments
// a sample arrived in, 1344 bytes each as Cyclone's), with or without the caller's CRC.
TEST_F(McapRoundTrip, BorrowedMessagesRoundTripAndAreReleasedOnceWritten) {
  for (const Compression c : {Compression::None, Compression::Zstd}) {
    std::vector<std::vector<std::byte>> samples;
    for (std::uint32_t k = 0; k < 12; ++k) samples.push_back(payload(k % 3 == 0 ? 600 * 1024 : 100 + 7 * k, k));
    WriterOptions o;
    o.compression = c;
    o.chunk_size = 1024 * 1024;  // several chunks, some mixing borrowed and copied bytes
    enum class Way { kCopied, kLent, kLentInPieces };
    auto write = [&](const fs::path& path, Way way) {
      Writer w(path, o);
      const auto ch = w.add_channel(w.add_schema("S", "omgidl", "struct S { long x; };"), "/t", "cdr", {});
      for (std::uint32_t i = 0; i < samples.size(); ++i) {
        const Message m{ch, i, 1000u + i, 1000u + i, samples[i]};
        if (way == Way::kCopied) {
          EXPECT_TRUE(w.write(m));
          continue;
        }
        std::weak_ptr<const void> weak;
        {
          auto owner = std::make_shared<int>(static_cast<int>(i));
          weak = owner;
          if (way == Way::kLent) {
            EXPECT_TRUE(w.write(m, std::move(owner), crc32(samples[i])));
          } else {
            std::vector<std::span<const std::byte>> pieces;
            for (std::size_t at = 0; at < samples[i].size(); at += 1344)
              pieces.push_back(std::span(samples[i]).subspan(at, std::min<std::size_t>(1344, samples[i].size() - at)));
            const auto crc = i % 2 == 0 ? std::optional(crc32(samples[i])) : std::nullopt;
            EXPECT_TRUE(w.write(Message{ch, i, 1000u + i, 1000u + i, {}}, pieces, std::move(owner), crc));
          }
        }
        EXPECT_TRUE(weak.expired()) << "message " << i << ": its buffer is still held";
      }
      EXPECT_TRUE(w.close());
    };
    write(file("copied.mcap"), Way::kCopied);
    const Reader copied(file("copied.mcap"));
    const auto want = read_all(copied);
    EXPECT_TRUE(data_section_crc_matches(file("copied.mcap")));
    for (const Way way : {Way::kLent, Way::kLentInPieces}) {
      SCOPED_TRACE(way == Way::kLent ? "lent" : "lent in pieces");
      write(file("lent.mcap"), way);
      const Reader lent(file("lent.mcap"));
      const auto got = read_all(lent);  // CRCs validated on the way
      ASSERT_EQ(got.size(), samples.size());
      for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].data, samples[i]);
        EXPECT_EQ(got[i].data, want[i].data);
        EXPECT_EQ(got[i].sequence, want[i].sequence);
      }
      EXPECT_EQ(lent.statistics()->message_count, samples.size());
      EXPECT_TRUE(data_section_crc_matches(file("lent.mcap")));
      if (c == Compression::None) {  // one chunk per lent message (4 of the 12), small ones between
        EXPECT_EQ(lent.statistics()->chunk_count, 5u);
      }
    }
  }
}

// The CRC every MCAP field holds: zlib's (CRC-32/ISO-HDLC), continued and combined.
TEST(McapCrc, IsTheZlibCrcContinuedAndCombined) {
  const std::string check = "123456789";
  const auto bytes = std::as_bytes(std::span(check));
  EXPECT_EQ(crc32(bytes), 0xCBF43926u);
  EXPECT_EQ(crc32(bytes.subspan(4), crc32(bytes.first(4))), 0xCBF43926u);
  EXPECT_EQ(crc32_combine(crc32(bytes.first(4)), crc32(bytes.subspan(4)), 5), 0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
  const auto big = payload(600 * 1024 + 13, 5);
  const std::span<const std::byte> all(big);
  EXPECT_EQ(crc32(all), crc32_combine(crc32(all.first(1000)), crc32(all.subspan(1000)), all.size() - 1000));
}

}  // namespace
}  // namespace mitori::mcap
