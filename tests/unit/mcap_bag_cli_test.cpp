// `mitori bag info` and `mitori bag recover` on finished, unfinished and broken recordings.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bag_info.hpp"
#include "bag_recover.hpp"
#include "mitori/mcap/mcap.hpp"
#include "support/scratch_dir.hpp"

namespace mitori::tools {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct CliRun {
  int code;
  std::string out, err;
};

class BagCli : public ::testing::Test {
 protected:
  // 10 s of /camera at 30 Hz (300 frames) and /pose at 100 Hz, in chunks of ~20 messages.
  fs::path record(bool finish) {
    const auto path = dir_ / "run.mcap";
    mcap::WriterOptions o;
    o.chunk_size = 20 * 2000;
    auto w = std::make_unique<mcap::Writer>(path, o);
    const auto s = w->add_schema("mitori_msgs/msg/Frame", "ros2msg", "");
    const auto cam = w->add_channel(s, "/camera", "cdr", {});
    const auto pose = w->add_channel(0, "/pose", "cdr", {});
    const auto burst = w->add_channel(0, "/burst", "cdr", {});  // the last 2 s only, at 50 Hz
    std::vector<std::byte> d(2000);
    const std::uint64_t t0 = 1'700'000'000'000'000'000ull;
    for (std::uint32_t i = 0; i <= 1000; ++i) {
      const auto t = t0 + i * 10'000'000ull;
      EXPECT_TRUE(w->write({pose, i, t, t, std::span(d).first(100)}));
      if (i % 10 < 3 && i < 1000) {
        EXPECT_TRUE(w->write({cam, i, t, t, d}));
      }
      if (i >= 800 && i % 2 == 0) {
        EXPECT_TRUE(w->write({burst, i, t, t, std::span(d).first(100)}));
      }
    }
    EXPECT_TRUE(w->add_metadata("mitori.loss", {{"/camera.lost", "7"}, {"/camera.late", "2"}}));
    if (finish) {
      EXPECT_TRUE(w->close());
      return path;
    }
    // kill -9: what is on disk before close() is what the recorder leaves behind.
    EXPECT_TRUE(w->flush_chunk());
    const auto killed = dir_ / "killed.mcap";
    fs::copy_file(path, killed);
    return killed;
  }

  CliRun info(const fs::path& p, bool json) {
    std::ostringstream out, err;
    const int code = bag_info(p, json, out, err);
    return {code, out.str(), err.str()};
  }

  testing::ScratchDir scratch_{"mcap_cli"};
  const fs::path& dir_ = scratch_.path();
};

TEST_F(BagCli, InfoOfAFinishedRecording) {
  const auto path = record(true);
  const CliRun r = info(path, false);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("indexed:     yes"));
  EXPECT_THAT(r.out, HasSubstr("messages:    1402"));
  EXPECT_THAT(r.out, HasSubstr("duration:    10.000 s"));
  EXPECT_THAT(r.out, HasSubstr("2023-11-14T22:13:20.000000000Z"));
  EXPECT_THAT(r.out, HasSubstr("compression: zstd"));
  EXPECT_THAT(r.out, HasSubstr("/camera"));
  EXPECT_THAT(r.out, HasSubstr("mitori_msgs/msg/Frame"));
  EXPECT_THAT(r.out, HasSubstr("lost"));
  EXPECT_THAT(r.out, HasSubstr("loss:        7 sample(s) lost on 1 of 3 topic(s) (the recorder's count)\n"
                               "  /camera: 7 lost (late 2)\n"));
  EXPECT_THAT(r.out, Not(HasSubstr("/camera.late: 2"))) << "the loss record is summarised, not listed";

  const CliRun j = info(path, true);
  ASSERT_EQ(j.code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["message_count"], 1402);
  EXPECT_EQ(doc["indexed"], true);
  EXPECT_NEAR(doc["duration_s"].get<double>(), 10.0, 1e-9);
  ASSERT_EQ(doc["channels"].size(), 3u);
  EXPECT_EQ(doc["channels"][0]["topic"], "/camera");
  EXPECT_EQ(doc["channels"][0]["count"], 300);
  EXPECT_NEAR(doc["channels"][0]["rate_hz"].get<double>(), 30.0, 1.0);
  // A topic of the last 2 s: its rate over its own span (to a chunk), not over the file's 10 s.
  EXPECT_EQ(doc["channels"][2]["topic"], "/burst");
  EXPECT_EQ(doc["channels"][2]["count"], 101);
  // The chunk that holds its first message began up to a chunk (here about 0.3 s) earlier.
  EXPECT_GE(doc["channels"][2]["active_s"].get<double>(), 2.0);
  EXPECT_LE(doc["channels"][2]["active_s"].get<double>(), 2.6);
  EXPECT_GT(doc["channels"][2]["rate_hz"].get<double>(), 38.0) << "not 101 over the file's 10 s";
  EXPECT_EQ(doc["channels"][0]["lost"], 7) << "a number, not a string";
  EXPECT_FALSE(doc["channels"][1].contains("lost"));
  EXPECT_GT(doc["compression"]["zstd"]["ratio"].get<double>(), 1.0);
  EXPECT_EQ(doc["metadata"][0]["name"], "mitori.loss");
}

TEST_F(BagCli, InfoOfAnUnfinishedRecordingSuggestsRecover) {
  const auto path = record(false);
  const auto chunks = mcap::Reader(path).chunks();
  ASSERT_GT(chunks.size(), 3u);
  fs::resize_file(path, chunks[3].chunk_start_offset + 50);
  const CliRun r = info(path, false);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("indexed:     no, 3 complete chunks"));
  EXPECT_THAT(r.err, HasSubstr("mitori bag recover"));

  std::ostringstream out, err;
  const auto dest = default_recover_output(path);
  EXPECT_EQ(dest, dir_ / "killed.recovered.mcap");
  ASSERT_EQ(bag_recover(path, dest, out, err), 0) << err.str();
  EXPECT_THAT(out.str(), HasSubstr("complete chunks into"));
  EXPECT_THAT(out.str(), HasSubstr("truncated"));
  const CliRun after = info(dest, false);
  EXPECT_EQ(after.code, 0) << after.err;
  std::uint64_t kept = 0;
  for (int k = 0; k < 3; ++k) {
    for (const auto& [id, n] : chunks[static_cast<std::size_t>(k)].message_counts) kept += n;
  }
  EXPECT_GT(kept, 0u);
  EXPECT_THAT(after.out, HasSubstr("messages:    " + std::to_string(kept) + "\n"));
}

TEST_F(BagCli, CorruptFilesFailWithAClearMessage) {
  const auto bad = dir_ / "bad.mcap";
  std::ofstream(bad) << "definitely not mcap";
  const CliRun r = info(bad, false);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("not an MCAP file"));
  EXPECT_THAT(r.err, HasSubstr("bag recover"));
  EXPECT_TRUE(r.out.empty());

  std::ostringstream out, err;
  EXPECT_EQ(bag_recover(bad, dir_ / "out.mcap", out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("not an MCAP file"));
  EXPECT_FALSE(fs::exists(dir_ / "out.mcap"));

  const CliRun missing = info(dir_ / "missing.mcap", false);
  EXPECT_EQ(missing.code, 1);
  EXPECT_THAT(missing.err, HasSubstr("missing.mcap"));
}

TEST_F(BagCli, RecoverOfACompleteFile) {
  const auto path = record(true);
  std::ostringstream out, err;
  EXPECT_EQ(bag_recover(path, dir_ / "copy.mcap", out, err), 0) << err.str();
  EXPECT_THAT(out.str(), HasSubstr("was complete"));
  EXPECT_EQ(bag_recover(path, path, out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("is the input"));
}

}  // namespace
}  // namespace mitori::tools
