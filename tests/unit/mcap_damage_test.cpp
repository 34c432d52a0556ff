// mitori::mcap on damaged files and failing disks: CRCs catch flipped bytes, a cut file is read
// up to its last complete chunk and recovered to exactly those chunks, and a full disk is an
// IoStatus that leaves the complete part of the file intact.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "mitori/mcap/mcap.hpp"
#include "support/scratch_dir.hpp"

namespace mitori::mcap {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kChunks = 5;
constexpr int kPerChunk = 10;

class McapDamage : public ::testing::Test {
 protected:
  // kChunks chunks of kPerChunk messages each, chunk k on log times 100k.., plus metadata.
  fs::path write_sample(Compression c, const std::string& name = "sample.mcap") {
    const auto path = dir_ / name;
    WriterOptions o;
    o.compression = c;
    o.chunk_size = 1 << 30;  // chunks close on flush_chunk() only
    Writer w(path, o);
    const auto s = w.add_schema("S", "ros2msg", "uint8[] d");
    const auto a = w.add_channel(s, "/a", "cdr", {});
    const auto b = w.add_channel(s, "/b", "cdr", {});
    EXPECT_TRUE(w.add_metadata("run", {{"k", "v"}}));
    std::vector<std::byte> data(1000);
    for (int k = 0; k < kChunks; ++k) {
      for (int i = 0; i < kPerChunk; ++i) {
        data[0] = static_cast<std::byte>(i);
        const auto t = static_cast<std::uint64_t>(100 * k + i);
        EXPECT_TRUE(w.write({i % 2 == 0 ? a : b, static_cast<std::uint32_t>(k * kPerChunk + i), t, t, data}));
      }
      EXPECT_TRUE(w.flush_chunk());
    }
    EXPECT_TRUE(w.close());
    return path;
  }

  static std::vector<char> bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path write_bytes(const std::string& name, const std::vector<char>& b, std::size_t n) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(n));
    return p;
  }

  testing::ScratchDir scratch_{"mcap_dmg"};
  const fs::path& dir_ = scratch_.path();
};

std::size_t count_messages(const Reader& r) {
  std::size_t n = 0;
  r.read_messages({}, [&](const MessageView&) { return ++n, true; });
  return n;
}

TEST_F(McapDamage, FlippedByteInAChunkIsACrcErrorNamingTheChunk) {
  const auto path = write_sample(Compression::None);
  const auto chunks = Reader(path).chunks();
  ASSERT_EQ(chunks.size(), static_cast<std::size_t>(kChunks));
  auto b = bytes(path);
  const auto bad = chunks[2].chunk_start_offset;
  b[bad + chunks[2].chunk_length - 10] ^= 0x5a;
  const auto damaged = write_bytes("flipped.mcap", b, b.size());
  const Reader r(damaged);
  try {
    count_messages(r);
    FAIL() << "expected a FormatError";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.offset(), bad);
    EXPECT_THAT(e.what(), HasSubstr("CRC mismatch"));
    EXPECT_THAT(e.what(), HasSubstr("chunk at offset " + std::to_string(bad)));
    EXPECT_THAT(e.what(), HasSubstr("flipped.mcap"));
  }
  Reader::ReadOptions trusting;
  trusting.validate_crcs = false;
  std::size_t n = 0;
  r.read_messages(trusting, [&](const MessageView&) { return ++n, true; });
  EXPECT_EQ(n, static_cast<std::size_t>(kChunks * kPerChunk));
}

TEST_F(McapDamage, FlippedByteInACompressedChunkIsAFormatErrorNamingTheChunk) {
  for (const Compression c : {Compression::Zstd, Compression::Lz4}) {
    const auto path = write_sample(c);
    const auto chunks = Reader(path).chunks();
    auto b = bytes(path);
    const auto bad = chunks[1].chunk_start_offset;
    b[bad + chunks[1].chunk_length / 2 + 20] ^= 0x01;
    const auto damaged = write_bytes("flipped.mcap", b, b.size());
    try {
      count_messages(Reader(damaged));
      FAIL() << "expected a FormatError";
    } catch (const FormatError& e) {
      EXPECT_EQ(e.offset(), bad) << e.what();
    }
  }
}

TEST_F(McapDamage, FlippedByteInTheSummaryFailsTheOpen) {
  const auto path = write_sample(Compression::Zstd);
  auto b = bytes(path);
  b[b.size() - 60] ^= 0x01;  // inside the summary offsets
  EXPECT_THROW(Reader(write_bytes("summary.mcap", b, b.size())), FormatError);
}

TEST_F(McapDamage, NotMcapOrCutBeforeTheFirstRecordIsAClearFormatError) {
  const auto path = write_sample(Compression::Zstd);
  const auto b = bytes(path);
  for (std::size_t cut : {std::size_t{0}, std::size_t{5}, std::size_t{8}, std::size_t{12}, std::size_t{20}}) {
    try {
      Reader r(write_bytes("cut.mcap", b, cut));
      FAIL() << "cut at " << cut;
    } catch (const FormatError& e) {
      EXPECT_THAT(e.what(), HasSubstr("cut.mcap"));
      EXPECT_THAT(e.what(), cut < 8 ? HasSubstr("not an MCAP file") : HasSubstr("truncated Header"));
    }
  }
  std::vector<char> text(64, 'x');
  EXPECT_THROW(Reader(write_bytes("text.mcap", text, text.size())), FormatError);
}

// Cut everywhere interesting: the reader sees the complete chunks before the cut, and recover
// copies exactly those.
TEST_F(McapDamage, TruncatedFilesReadAndRecoverExactlyTheCompleteChunks) {
  for (const Compression c : {Compression::None, Compression::Zstd, Compression::Lz4}) {
    const auto path = write_sample(c);
    const auto b = bytes(path);
    const auto chunks = Reader(path).chunks();
    ASSERT_EQ(chunks.size(), static_cast<std::size_t>(kChunks));
    struct Cut {
      std::size_t at;
      int complete;
    };
    const auto end_of = [&](int k) {  // end of chunk k and its message indexes
      const auto& ch = chunks[static_cast<std::size_t>(k)];
      return static_cast<std::size_t>(ch.chunk_start_offset + ch.chunk_length + ch.message_index_length);
    };
    const auto start_of = [&](int k) {
      return static_cast<std::size_t>(chunks[static_cast<std::size_t>(k)].chunk_start_offset);
    };
    const std::vector<Cut> cuts = {
        {start_of(0), 0},
        {start_of(0) + 5, 0},
        {start_of(0) + 100, 0},
        {end_of(0) - 3, 1},
        {end_of(0), 1},
        {start_of(3) + 40, 3},
        {end_of(kChunks - 1), kChunks},
        {b.size() - 1, kChunks},
        {b.size() - 100, kChunks},
    };
    for (const Cut& cut : cuts) {
      SCOPED_TRACE("compression " + std::string(compression_name(c)) + ", cut at " + std::to_string(cut.at) + " of " +
                   std::to_string(b.size()));
      const auto cut_path = write_bytes("cut.mcap", b, cut.at);
      const Reader r(cut_path);
      EXPECT_FALSE(r.indexed());
      EXPECT_FALSE(r.scan_problem().empty());
      EXPECT_EQ(r.chunks().size(), static_cast<std::size_t>(cut.complete));
      EXPECT_EQ(r.statistics()->message_count, static_cast<std::uint64_t>(cut.complete * kPerChunk));
      EXPECT_EQ(count_messages(r), static_cast<std::size_t>(cut.complete * kPerChunk));
      if (cut.complete > 0) {
        EXPECT_EQ(r.channels().size(), 2u);
      }

      const auto out = dir_ / "recovered.mcap";
      const RecoverReport rep = recover(cut_path, out, {});
      EXPECT_FALSE(rep.was_complete);
      EXPECT_FALSE(rep.stopped_because.empty());
      EXPECT_EQ(rep.chunks_recovered, static_cast<std::uint64_t>(cut.complete));
      EXPECT_EQ(rep.messages_recovered, static_cast<std::uint64_t>(cut.complete * kPerChunk));
      const Reader back(out);
      EXPECT_TRUE(back.indexed());
      EXPECT_EQ(back.statistics()->message_count, rep.messages_recovered);
      EXPECT_EQ(back.metadata().size(), 1u);
      EXPECT_EQ(count_messages(back), rep.messages_recovered);
      const std::size_t kept = cut.complete == 0 ? start_of(0) : end_of(cut.complete - 1);
      if (cut.complete < kChunks && cut.at >= kept) {
        EXPECT_EQ(rep.bytes_dropped, cut.at - kept);
      }
    }
  }
}

TEST_F(McapDamage, RecoverOfACompleteFileSaysSoAndCopiesEverything) {
  const auto path = write_sample(Compression::Lz4);
  const auto out = dir_ / "copy.mcap";
  const RecoverReport rep = recover(path, out, {});
  EXPECT_TRUE(rep.was_complete);
  EXPECT_TRUE(rep.stopped_because.empty()) << rep.stopped_because;
  EXPECT_EQ(rep.bytes_dropped, 0u);
  EXPECT_EQ(rep.chunks_recovered, static_cast<std::uint64_t>(kChunks));
  EXPECT_EQ(count_messages(Reader(out)), static_cast<std::size_t>(kChunks * kPerChunk));
}

TEST_F(McapDamage, RecoverStopsAtACorruptChunk) {
  const auto path = write_sample(Compression::None);
  const auto chunks = Reader(path).chunks();
  auto b = bytes(path);
  b[chunks[3].chunk_start_offset + chunks[3].chunk_length - 10] ^= 0x5a;
  const RecoverReport rep = recover(write_bytes("bad.mcap", b, b.size()), dir_ / "out.mcap", {});
  EXPECT_EQ(rep.chunks_recovered, 3u);
  EXPECT_EQ(rep.messages_recovered, static_cast<std::uint64_t>(3 * kPerChunk));
  EXPECT_THAT(rep.stopped_because, HasSubstr("CRC mismatch"));
  EXPECT_FALSE(rep.was_complete);
}

TEST_F(McapDamage, DevFullIsAnIoStatusNotACrash) {
  WriterOptions o;
  o.chunk_size = 4096;
  Writer w("/dev/full", o);
  const auto c = w.add_channel(0, "/x", "cdr", {});
  std::vector<std::byte> data(5000);
  const IoStatus s = w.write({c, 0, 1, 1, data});
  ASSERT_FALSE(s);
  EXPECT_THAT(s.error, HasSubstr("/dev/full"));
  EXPECT_THAT(s.error, HasSubstr("No space left on device"));
  EXPECT_THAT(s.error, HasSubstr("after 0 bytes"));
  EXPECT_FALSE(w.write({c, 1, 2, 2, data}));  // stays failed
  EXPECT_FALSE(w.add_metadata("m", {}));
  EXPECT_FALSE(w.close());
  EXPECT_FALSE(w.close());
}

// A file size limit stands in for a full disk at an arbitrary point: the failed chunk is cut
// off and close() still indexes everything before it.
TEST_F(McapDamage, DiskFullMidRecordingKeepsTheCompleteChunksIndexed) {
  const auto path = dir_ / "full.mcap";
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit limit = old;
  limit.rlim_cur = 300 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);

  WriterOptions o;
  o.compression = Compression::None;
  o.chunk_size = 64 * 1024;
  std::uint64_t accepted = 0;
  IoStatus failure;
  IoStatus closed;
  {
    Writer w(path, o);
    const auto c = w.add_channel(0, "/x", "cdr", {});
    std::vector<std::byte> data(10 * 1024);
    for (std::uint32_t i = 0; i < 100; ++i) {
      const IoStatus s = w.write({c, i, i, i, data});
      if (!s) {
        failure = s;
        break;
      }
      ++accepted;
    }
    closed = w.close();
  }
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
  std::signal(SIGXFSZ, old_handler);

  ASSERT_FALSE(failure);
  EXPECT_THAT(failure.error, HasSubstr("File too large"));
  EXPECT_FALSE(closed);  // the caller learns that data was lost
  const Reader r(path);
  EXPECT_TRUE(r.indexed());
  const auto n = r.statistics()->message_count;
  EXPECT_GT(n, 0u);
  EXPECT_LT(n, accepted + 1);
  EXPECT_EQ(count_messages(r), n);
}

}  // namespace
}  // namespace mitori::mcap
