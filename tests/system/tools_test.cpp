// The `mitori` live tools and recorder as a user runs them: separate processes on an isolated
// domain, checked against what this test process publishes and receives itself.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "mitori/dyntype/cdr.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/mcap/reader.hpp"
#include "mitori/mesh/discovery.hpp"
#include "mitori/mesh/dynamic.hpp"
#include "mitori/mesh/mesh.hpp"
#include "support/process_group.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using testing::ProcessGroup;
using testing::shipped_qos;
using testing::test_domain;

using Bytes = std::vector<std::byte>;

// Collects the raw bytes of every sample on a topic, in arrival order.
class RawCollector {
 public:
  RawCollector(const mesh::Participant& p, const std::string& topic,
               const std::string& type_name = "mitori::perception::ObjectPose")
      : reader_(p, type_name, true, topic, reliable_keep_all()) {}
  static mesh::Qos reliable_keep_all() {
    qos::Policies policies = qos::default_policies(qos::Role::kReader);
    policies.reliability = qos::Reliability::kReliable;
    policies.history = {qos::HistoryKind::kKeepAll, 1};
    return mesh::make_qos(policies, qos::Role::kReader);
  }
  size_t poll() {
    while (reader_.take_samples([&](mesh::RawSample&& sample, const mesh::RawSampleInfo& info) {
      if (!info.valid_data) return;
      Bytes& b = samples_.emplace_back();
      for (const auto& piece : sample.pieces()) b.insert(b.end(), piece.begin(), piece.end());
      if (sample.pieces().size() > 1) ++in_pieces_;
    }) > 0) {}
    return samples_.size();
  }
  // How many arrived in several pieces (large samples from another process).
  size_t in_pieces() const { return in_pieces_; }
  bool wait_for(size_t n, std::chrono::milliseconds timeout) {
    return mesh::wait_until([&] { return poll() >= n; }, timeout);
  }
  const std::vector<Bytes>& samples() const { return samples_; }

 private:
  mesh::RawReader reader_;
  std::vector<Bytes> samples_;
  size_t in_pieces_ = 0;
};

mitori_perception_ObjectPose pose(uint32_t i) {
  mitori_perception_ObjectPose p{};
  std::snprintf(p.object_id, sizeof p.object_id, "%s", i % 2 == 0 ? "peg" : "holed_block");
  p.header.seq = i;
  p.header.stamp_ns = 1000 + static_cast<int64_t>(i);
  std::snprintf(p.header.frame_id, sizeof p.header.frame_id, "world");
  p.role = i % 2 == 0 ? mitori_perception_ROLE_GRASPED : mitori_perception_ROLE_ENVIRONMENT;
  p.world_T_object.position_m.x = 0.001 * i;
  p.world_T_object.orientation.w = 1.0;
  p.fit_error_m = 1e-4 * i;
  p.inlier_count = 100 + i;
  return p;
}

class Tools : public ::testing::Test {
 protected:
  // Each run starts with an empty folder: files of an earlier run must not count.
  static std::filesystem::path fresh(std::filesystem::path dir) {
    std::filesystem::remove_all(dir);
    return dir;
  }
  Tools()
      : logs_(fresh(std::filesystem::path(MITORI_TEST_OUTPUT_DIR) /
                    ::testing::UnitTest::GetInstance()->current_test_info()->name())),
        participant_(test_domain(), shipped_qos()),
        processes_(logs_) {
    std::filesystem::create_directories(logs_);
  }

  std::vector<std::string> cli(std::vector<std::string> args) {
    args.insert(args.begin(), MITORI_CLI_BIN);
    if (args.size() > 1 && args[1] != "bag" && args[1] != "deploy") {
      // Every live verb takes the domain; bag verbs never touch DDS.
      args.insert(args.begin() + 2, {"--domain", std::to_string(test_domain())});
    }
    return args;
  }
  pid_t start(const std::string& name, std::vector<std::string> args) {
    return processes_.spawn(name, cli(std::move(args)));
  }
  // Runs to the end; the exit code and everything it printed.
  std::pair<int, std::string> run(const std::string& name, std::vector<std::string> args,
                                  std::chrono::milliseconds timeout = 30s) {
    const pid_t pid = start(name, std::move(args));
    const auto rc = processes_.wait_exit(pid, timeout);
    if (!rc) processes_.signal(pid, SIGKILL);
    return {rc.value_or(-1), processes_.log_of(name)};
  }
  static std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  }
  static std::vector<nlohmann::json> json_lines(const std::string& text) {
    std::vector<nlohmann::json> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line[0] == '{') out.push_back(nlohmann::json::parse(line));
    return out;
  }
  std::string file(const std::string& name) const { return (logs_ / name).string(); }

  bool wait_log(const std::string& process, const std::string& text, std::chrono::milliseconds timeout = 10s) {
    return mesh::wait_until([&] { return processes_.log_of(process).find(text) != std::string::npos; }, timeout);
  }
  // The recorder's reader has matched the test's writer: what is written now is recorded.
  void wait_recorder_matched(const std::string& process, const std::string& topic) {
    ASSERT_TRUE(wait_log(process, topic + ": 1 writer(s) matched")) << processes_.log_of(process);
  }
  // The newest "N msgs" of the recorder's once-a-second status line.
  uint64_t recorded_so_far(const std::string& process) {
    const std::string log = processes_.log_of(process);
    const auto at = log.rfind(" msgs");
    if (at == std::string::npos) return 0;
    const auto start = log.rfind(' ', at - 1);
    return std::stoull(log.substr(start + 1, at - start - 1));
  }
  bool wait_recorded(const std::string& process, uint64_t n, std::chrono::milliseconds timeout = 10s) {
    return mesh::wait_until([&] { return recorded_so_far(process) >= n; }, timeout);
  }

  // Poses first..last-1, in bursts the topic's history holds (keep_last 64 per instance), each
  // recorded by `process` before the next: beyond it a reliable writer drops what a reader has
  // not yet acknowledged, which is the QoS's promise, not the recorder's to keep.
  void write_recorded(mesh::Writer<mitori_perception_ObjectPose>& writer, uint32_t first, uint32_t last,
                      const std::string& process) {
    constexpr uint32_t kBurst = 60;
    for (uint32_t i = first; i < last; ++i) {
      EXPECT_TRUE(writer.write(pose(i)));
      if ((i + 1 - first) % kBurst == 0) {
        EXPECT_TRUE(wait_recorded(process, i + 1)) << processes_.log_of(process);
      }
    }
  }

  // Records `n` poses published by this process; returns the bytes the recorder was sent.
  std::vector<Bytes> record_poses(const std::string& out, uint32_t n) {
    RawCollector original(participant_, "object_poses");
    mesh::Writer<mitori_perception_ObjectPose> writer(participant_, "object_poses");
    const pid_t rec = start("record", {"record", "-o", out, "object_poses", "--compression", "lz4"});
    // As a user would: start publishing once the recorder says it has matched the writer.
    wait_recorder_matched("record", "object_poses");
    EXPECT_TRUE(writer.wait_for_readers(2, 10s)) << processes_.log_of("record");
    write_recorded(writer, 0, n, "record");
    EXPECT_TRUE(original.wait_for(n, 10s));
    EXPECT_TRUE(wait_recorded("record", n)) << processes_.log_of("record");
    processes_.signal(rec, SIGINT);
    EXPECT_EQ(processes_.wait_exit(rec, 10s), 0) << processes_.log_of("record");
    return original.samples();
  }

  void TearDown() override {
    if (HasFailure()) {
      for (const auto& entry : std::filesystem::directory_iterator(logs_))
        if (entry.path().extension() == ".log")
          std::cerr << "---- " << entry.path().filename() << " ----\n"
                    << processes_.log_of(entry.path().stem().string()) << "\n";
    }
  }

  std::filesystem::path logs_;
  mesh::Participant participant_;
  ProcessGroup processes_;
};

TEST_F(Tools, TopicsInfoEchoAndHzSeeAServiceWhoseTypesTheyAreNotGiven) {
  const pid_t source = processes_.spawn(
      "source", {MITORI_FRAME_SOURCE_BIN, "--domain", std::to_string(test_domain()), "--name", "source"});
  // A reader whose QoS cannot match the best-effort frames, for `info` to flag.
  mesh::Reader<mitori_sensing_DepthFrame> picky(participant_, "depth_frames", {"command_event"});

  auto [names_rc, names] = run("topics_names", {"topics", "--settle", "1.5"});
  EXPECT_EQ(names_rc, 0) << names;
  EXPECT_THAT(lines(names), ::testing::Contains("depth_frames")) << "one name a line";
  auto [typed_rc, typed] = run("topics_types", {"topics", "-t", "--settle", "1.5"});
  EXPECT_EQ(typed_rc, 0) << typed;
  EXPECT_THAT(lines(typed), ::testing::Contains("depth_frames [mitori::sensing::DepthFrame]"));
  auto [topics_rc, topics] = run("topics", {"topics", "-v", "--settle", "1.5"});
  EXPECT_EQ(topics_rc, 0) << topics;
  EXPECT_THAT(topics, HasSubstr("depth_frames  [mitori::sensing::DepthFrame]  1 writer(s), 1 reader(s)"));
  EXPECT_THAT(topics, HasSubstr("mitori-frame-source"));

  auto [info_rc, info] = run("info", {"info", "depth_frames"});
  EXPECT_EQ(info_rc, 0) << info;
  EXPECT_THAT(info, HasSubstr("incompatible reliability: the writer offers best_effort, the reader requests reliable"));

  auto [echo_rc, echo] = run("echo", {"echo", "depth_frames", "-n", "2"});
  EXPECT_EQ(echo_rc, 0) << echo;
  const auto samples = json_lines(echo);
  ASSERT_EQ(samples.size(), 2u) << echo;
  EXPECT_EQ(samples[0]["width"], 280);
  EXPECT_EQ(samples[0]["camera_id"], "camera0");
  EXPECT_EQ(samples[0]["depth"]["length"], 280 * 200);  // summarised, not 56000 numbers
  EXPECT_EQ(samples[1]["header"]["seq"].get<uint64_t>(), samples[0]["header"]["seq"].get<uint64_t>() + 1);

  auto [field_rc, field] = run("echo_field", {"echo", "depth_frames", "--once", "--field", "header.frame_id"});
  EXPECT_EQ(field_rc, 0);
  EXPECT_THAT(field, HasSubstr("\"camera0_optical\""));
  auto [typo_rc, typo] = run("echo_typo", {"echo", "depth_frames", "--once", "--field", "header.frameid"});
  EXPECT_EQ(typo_rc, 1) << "not null for ever";
  EXPECT_THAT(typo, HasSubstr("--field header.frameid: 'mitori::sensing::DepthFrame.header' has no member 'frameid' "
                              "(its members: stamp_ns, seq, frame_id)"));

  auto [hz_rc, hz] = run("hz", {"hz", "depth_frames", "--duration", "2.5", "--json"});
  EXPECT_EQ(hz_rc, 0) << hz;
  const auto reports = json_lines(hz);
  ASSERT_FALSE(reports.empty());
  EXPECT_GT(reports.back()["total"].get<uint64_t>(), 10u);
  EXPECT_NEAR(reports.back()["rate_hz"].get<double>(), 15.0, 3.0);  // a 15 Hz source, not a timing claim
  EXPECT_EQ(reports.back()["lost"], 0);

  auto [bw_rc, bw] = run("bw", {"bw", "depth_frames", "--duration", "1.5", "--json"});
  EXPECT_EQ(bw_rc, 0) << bw;
  EXPECT_GT(json_lines(bw).back()["size_mean"].get<double>(), 280 * 200 * 2);

  processes_.signal(source, SIGINT);
  EXPECT_EQ(processes_.wait_exit(source, 10s), 0);
}

TEST_F(Tools, PubPublishesJsonThatATypedReaderReceives) {
  mesh::Reader<mitori_perception_ObjectPose> reader(participant_, "object_poses");
  auto [rc, out] = run("pub", {"pub", "object_poses",
                               R"({"object_id": "peg", "role": "ROLE_GRASPED", "header": {"seq": 7},
                                   "world_T_object": {"position_m": {"x": 0.25}, "orientation": {"w": 1}},
                                   "inlier_count": 42})",
                               "--count", "3", "--rate", "50"});
  ASSERT_EQ(rc, 0) << out;
  std::vector<mitori_perception_ObjectPose> got;
  mesh::wait_until(
      [&] {
        for (auto s : reader.take())
          if (s.valid()) got.push_back(s.data);
        return got.size() >= 3;
      },
      5s);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_STREQ(got[0].object_id, "peg");
  EXPECT_EQ(got[0].header.seq, 7u);
  EXPECT_EQ(got[0].role, mitori_perception_ROLE_GRASPED);
  EXPECT_DOUBLE_EQ(got[0].world_T_object.position_m.x, 0.25);
  EXPECT_EQ(got[0].inlier_count, 42u);

  auto [bad_rc, bad] = run("pub_bad", {"pub", "object_poses", R"({"inlier_cuont": 1})"});
  EXPECT_EQ(bad_rc, 1);
  EXPECT_THAT(bad, HasSubstr("inlier_cuont"));
}

TEST_F(Tools, ARecordingReplaysByteIdenticalSamplesInOrder) {
  const std::string bag = file("poses.mcap");
  const auto original = record_poses(bag, 300);
  ASSERT_EQ(original.size(), 300u);

  auto [info_rc, info] = run("bag_info", {"bag", "info", bag, "--json"});
  ASSERT_EQ(info_rc, 0) << info;
  auto [cat_rc, cat] = run("bag_cat", {"bag", "cat", bag, "--json"});
  ASSERT_EQ(cat_rc, 0) << cat;
  const auto lines = json_lines(cat);
  ASSERT_EQ(lines.size(), 300u);
  EXPECT_EQ(lines[5]["data"]["inlier_count"], 105);
  EXPECT_EQ(lines[5]["data"]["object_id"], "holed_block");

  RawCollector replayed(participant_, "poses_replay");
  auto [play_rc, play] =
      run("play", {"play", bag, "--remap", "object_poses:=poses_replay", "--wait-subscribers", "1", "--no-keyboard"});
  ASSERT_EQ(play_rc, 0) << play;
  EXPECT_THAT(play, HasSubstr(": 1 topic(s), 300 message(s) over "));
  EXPECT_THAT(play, HasSubstr("[play] ")) << "a progress line";
  EXPECT_THAT(play, HasSubstr(" msgs  "));
  ASSERT_TRUE(replayed.wait_for(300, 10s));
  EXPECT_TRUE(replayed.samples() == original) << "replayed bytes or order differ";

  // A typed subscriber of the original topic gets them as two instances: Cyclone computes the
  // keys from the replayed bytes. Its keep-last history may drop some of a burst, so the check
  // is the order within each instance and that each ends with its last recorded sample.
  mesh::Reader<mitori_perception_ObjectPose> typed(participant_, "object_poses");
  auto [play2_rc, play2] = run("play2", {"play", bag, "--wait-subscribers", "1", "--no-keyboard"});
  ASSERT_EQ(play2_rc, 0) << play2;
  std::map<std::string, std::vector<uint64_t>> by_object;
  mesh::wait_until(
      [&] {
        for (auto s : typed.take())
          if (s.valid()) by_object[s.data.object_id].push_back(s.data.header.seq);
        return by_object["peg"].size() > 0 && by_object["peg"].back() == 298 && by_object["holed_block"].size() > 0 &&
               by_object["holed_block"].back() == 299;
      },
      10s);
  ASSERT_EQ(by_object.size(), 2u);
  for (const auto& [object, seqs] : by_object) {
    EXPECT_TRUE(std::is_sorted(seqs.begin(), seqs.end())) << object;
    EXPECT_EQ(seqs.back(), object == "peg" ? 298u : 299u) << object;
  }
}

// Depth frames of 640x480 (600 KiB) arrive in ~460 fragments: the recorder writes them as they
// arrived, without gathering them, and a replay gives back the same bytes (received in pieces by
// this process, as the recorder received them).
TEST_F(Tools, LargeSamplesKeptInTheirFragmentsAreRecordedAndReplayedByteIdentical) {
  constexpr uint32_t kFrames = 12, kWidth = 640, kHeight = 480;
  const std::string bag = file("frames.mcap");
  RawCollector original(participant_, "big_frames", "mitori::sensing::DepthFrame");
  // Not a catalogue topic (a typed writer would take depth_frames' best-effort QoS): raw CDR,
  // reliable keep-all, so nothing of the burst is dropped on the way.
  const auto type =
      mesh::DynamicType::of_descriptor(participant_, idl::TopicType<mitori_sensing_DepthFrame>::descriptor());
  qos::Policies policies = qos::default_policies(qos::Role::kWriter);
  policies.reliability = qos::Reliability::kReliable;
  policies.history = {qos::HistoryKind::kKeepAll, 1};
  mesh::RawWriter writer(participant_, type->blobs(), "big_frames", mesh::make_qos(policies, qos::Role::kWriter),
                         type->type());
  const pid_t rec = start("record", {"record", "-o", bag, "big_frames", "--compression", "none"});
  wait_recorder_matched("record", "big_frames");
  ASSERT_TRUE(mesh::wait_until([&] { return writer.matched_readers() >= 2; }, 10s)) << processes_.log_of("record");
  for (uint32_t i = 0; i < kFrames; ++i) {
    nlohmann::ordered_json depth = nlohmann::ordered_json::array();
    for (uint32_t k = 0; k < kWidth * kHeight; ++k) depth.push_back(static_cast<uint16_t>(k * 7 + i * 131));
    const nlohmann::ordered_json frame = {{"camera_id", i % 2 == 0 ? "left" : "right"},
                                          {"header", {{"seq", i}}},
                                          {"width", kWidth},
                                          {"height", kHeight},
                                          {"depth", std::move(depth)}};
    const auto cdr = dyn::encode(*type->type(), frame, dyn::default_encoding(*type->type()));
    ASSERT_TRUE(cdr.ok()) << cdr.error;
    ASSERT_TRUE(writer.write(cdr.bytes));
  }
  ASSERT_TRUE(original.wait_for(kFrames, 10s));
  ASSERT_TRUE(wait_recorded("record", kFrames)) << processes_.log_of("record");
  processes_.signal(rec, SIGINT);
  ASSERT_EQ(processes_.wait_exit(rec, 10s), 0) << processes_.log_of("record");

  mcap::Reader reader(bag);
  std::vector<Bytes> recorded;
  reader.read_messages({}, [&](const mcap::MessageView& m) {  // every CRC checked on the way
    recorded.emplace_back(m.data.begin(), m.data.end());
    return true;
  });
  EXPECT_TRUE(recorded == original.samples()) << "recorded bytes differ from the written ones";

  RawCollector replayed(participant_, "frames_replay", "mitori::sensing::DepthFrame");
  auto [play_rc, play] =
      run("play", {"play", bag, "--remap", "big_frames:=frames_replay", "--wait-subscribers", "1", "--no-keyboard"});
  ASSERT_EQ(play_rc, 0) << play;
  ASSERT_TRUE(replayed.wait_for(kFrames, 10s));
  EXPECT_TRUE(replayed.samples() == original.samples()) << "replayed bytes or order differ";
  EXPECT_EQ(replayed.in_pieces(), kFrames) << "frames from another process arrive in fragments";
}

TEST_F(Tools, PlaybackIsDrivenFromTheControlTopicAndLockstepWaitsForEveryAck) {
  const std::string bag = file("poses.mcap");
  ASSERT_EQ(record_poses(bag, 20).size(), 20u);

  // Lockstep: sample k+1 only once "probe" has acknowledged k.
  RawCollector got(participant_, "object_poses");
  mesh::Writer<mitori_playback_PlaybackAck> ack(participant_, "play_ack");
  const pid_t player = start("lockstep", {"play", bag, "--lockstep", "probe", "--no-keyboard"});
  ASSERT_TRUE(got.wait_for(1, 10s)) << processes_.log_of("lockstep");
  EXPECT_FALSE(got.wait_for(2, 500ms)) << "the player went on without an acknowledgement";
  for (uint64_t k = 1; k <= 20; ++k) {
    ASSERT_TRUE(got.wait_for(k, 5s)) << "sample " << k;
    mitori_playback_PlaybackAck a{};
    std::snprintf(a.subscriber, sizeof a.subscriber, "probe");
    a.processed = k;
    ASSERT_TRUE(ack.write(a));
  }
  EXPECT_EQ(processes_.wait_exit(player, 10s), 0) << processes_.log_of("lockstep");
  EXPECT_EQ(got.poll(), 20u);

  // Paused at start, stepped once, then resumed, all over play_control.
  RawCollector second(participant_, "poses2");
  mesh::Writer<mitori_playback_PlaybackControl> control(participant_, "play_control");
  const pid_t paused = start(
      "paused", {"play", bag, "--start-paused", "--name", "p1", "--remap", "object_poses:=poses2", "--no-keyboard"});
  ASSERT_TRUE(control.wait_for_readers(1, 10s));
  EXPECT_FALSE(second.wait_for(1, 700ms)) << "a paused player published";
  auto command = [&](mitori_playback_PlaybackCommand c, const char* who) {
    mitori_playback_PlaybackControl m{};
    std::snprintf(m.player, sizeof m.player, "%s", who);
    m.command = c;
    ASSERT_TRUE(control.write(m));
  };
  command(mitori_playback_PLAYBACK_STEP, "p1");
  ASSERT_TRUE(second.wait_for(1, 5s));
  command(mitori_playback_PLAYBACK_RESUME, "another-player");  // not for p1: ignored
  EXPECT_FALSE(second.wait_for(2, 500ms)) << "a command for another player was obeyed";
  command(mitori_playback_PLAYBACK_RESUME, "p1");
  EXPECT_TRUE(second.wait_for(20, 10s));
  EXPECT_EQ(processes_.wait_exit(paused, 10s), 0) << processes_.log_of("paused");
}

TEST_F(Tools, AKilledRecordingIsRecoveredChunkByChunk) {
  const pid_t source = processes_.spawn(
      "source", {MITORI_FRAME_SOURCE_BIN, "--domain", std::to_string(test_domain()), "--name", "source"});
  const std::string bag = file("killed.mcap");
  const pid_t rec = start("record", {"record", "-o", bag, "depth_frames", "--flush", "0.2"});
  // Two seconds of frames, several chunks of them closed on disk, then the recorder dies.
  ASSERT_TRUE(wait_recorded("record", 30, 15s)) << processes_.log_of("record");
  processes_.signal(rec, SIGKILL);
  processes_.wait_exit(rec, 5s);
  processes_.signal(source, SIGINT);
  processes_.wait_exit(source, 10s);

  auto [info_rc, info] = run("info_killed", {"bag", "info", bag});
  EXPECT_THAT(info, HasSubstr("recover"));
  const std::string fixed = file("fixed.mcap");
  auto [rec_rc, report] = run("recover", {"bag", "recover", bag, "-o", fixed});
  ASSERT_EQ(rec_rc, 0) << report;
  mcap::Reader reader(fixed);
  EXPECT_TRUE(reader.indexed());
  ASSERT_TRUE(reader.statistics());
  // 2.5 s at 15 Hz with a chunk closed every 0.2 s: all but the last fraction of a second.
  EXPECT_GT(reader.statistics()->message_count, 15u);
  uint64_t decoded = 0;
  reader.read_messages({}, [&](const mcap::MessageView&) { return ++decoded, true; });
  EXPECT_EQ(decoded, reader.statistics()->message_count);
}

TEST_F(Tools, LossIsCountedFromSequenceGapsAndFailsTheRecordingWhenAsked) {
  mesh::Writer<mitori_perception_ObjectPose> writer(participant_, "object_poses");
  const std::string bag = file("gaps.mcap");
  const pid_t rec = start("record", {"record", "-o", bag, "object_poses", "--fail-on-loss"});
  wait_recorder_matched("record", "object_poses");
  // The writer numbers its samples 1..10 but 4, 5 and 8 never leave it.
  for (uint32_t i : {1u, 2u, 3u, 6u, 7u, 9u, 10u}) ASSERT_TRUE(writer.write(pose(i)));
  // Seen while recording, on the live status line, not only at the end.
  EXPECT_TRUE(wait_recorded("record", 7)) << processes_.log_of("record");
  EXPECT_THAT(processes_.log_of("record"), HasSubstr("lost 3"));
  processes_.signal(rec, SIGINT);
  EXPECT_EQ(processes_.wait_exit(rec, 10s), 3) << processes_.log_of("record");
  EXPECT_THAT(processes_.log_of("record"),
              HasSubstr("LOST 3 sample(s): object_poses 3 (0 by DDS status, 3 by sequence gaps)"));
  auto [info_rc, info] = run("bag_info", {"bag", "info", bag, "--json"});
  ASSERT_EQ(info_rc, 0) << info;
  const auto j = nlohmann::json::parse(info);
  EXPECT_EQ(j["channels"][0]["count"], 7);
  EXPECT_EQ(j["channels"][0]["lost"], 3);
}

// The recorder takes in batches, but a control stream's sample leaves the reader's history 4 ms
// after it was written (its lifespan), taken or not: batches of 5 ms lost one sample in five.
TEST_F(Tools, AControlStreamWhoseSamplesExpireIn4msIsRecordedWhole) {
  const std::string bag = file("arm.mcap");
  const pid_t rec = start("record", {"record", "-o", bag, "arm_state", "--wait", "0"});
  auto [pub_rc, pub] =
      run("pub", {"pub", "arm_state", R"({"arm_id": 0})", "-c", "2000", "-r", "1000", "--wait-matched", "10"});
  ASSERT_EQ(pub_rc, 0) << pub;
  wait_recorded("record", 2000, 3s);
  processes_.signal(rec, SIGINT);
  EXPECT_EQ(processes_.wait_exit(rec, 10s), 0) << processes_.log_of("record");
  auto [info_rc, info] = run("bag_info", {"bag", "info", bag, "--json"});
  ASSERT_EQ(info_rc, 0) << info;
  const auto j = nlohmann::json::parse(info);
  ASSERT_EQ(j["channels"].size(), 1u) << info;
  const int count = j["channels"][0]["count"], lost = j["channels"][0]["lost"];
  // `pub` starts once its writer has matched the recorder, which may not yet have matched it
  // back: a first best-effort sample or two can go before that, and the recorder counts them.
  const int before_match = j["channels"][0]["missed_before_match"];
  EXPECT_EQ(count + lost + before_match, 2000) << info;
  EXPECT_LE(before_match, 5) << info;
  // A sample kept from the recorder for 4 ms by a busy test machine expires too (the writer's
  // promise: stale is worse than none), so a few may go; batching past the lifespan lost 400.
  EXPECT_LT(lost, 100) << info;
}

TEST_F(Tools, ACatalogueTopicIsRecordedFromAWritersFirstSample) {
  const std::string bag = file("first.mcap");
  const pid_t rec = start("record", {"record", "-o", bag, "skill_command", "--wait", "0"});
  // The recorder's reader is on the mesh before any writer of the topic exists.
  mesh::Discovery discovery(participant_);
  ASSERT_TRUE(discovery.wait_for(
      [](const mesh::Discovery& d) {
        const auto all = d.endpoints("skill_command");
        return std::any_of(all.begin(), all.end(), [](const auto& e) { return e.side == mesh::Side::kReader; });
      },
      10s))
      << "no reader of skill_command before its first writer\n"
      << processes_.log_of("record");
  // A writer that publishes as soon as a reader has matched, from its first number on.
  auto [pub_rc, pub] =
      run("pub", {"pub", "skill_command", R"({"command_id": 7})", "-c", "10", "-r", "200", "--wait-matched", "10"});
  ASSERT_EQ(pub_rc, 0) << pub;
  EXPECT_TRUE(wait_recorded("record", 10)) << processes_.log_of("record");
  processes_.signal(rec, SIGINT);
  EXPECT_EQ(processes_.wait_exit(rec, 10s), 0) << processes_.log_of("record");
  auto [info_rc, info] = run("bag_info", {"bag", "info", bag, "--json"});
  ASSERT_EQ(info_rc, 0) << info;
  const auto j = nlohmann::json::parse(info);
  ASSERT_EQ(j["channels"].size(), 1u) << "only the topic that had samples has a channel\n" << info;
  EXPECT_EQ(j["channels"][0]["count"], 10);
  EXPECT_EQ(j["channels"][0]["lost"], 0);
  EXPECT_EQ(j["channels"][0]["missed_before_match"], 0);
  auto [cat_rc, cat] = run("bag_cat", {"bag", "cat", bag, "--json"});
  ASSERT_EQ(cat_rc, 0) << cat;
  const auto samples = json_lines(cat);
  ASSERT_EQ(samples.size(), 10u);
  EXPECT_EQ(samples.front()["data"]["header"]["seq"], 1) << "the writer's first sample is in the recording";
}

TEST_F(Tools, AWriterThatStartedBeforeTheRecorderHasItsEarlierSamplesCountedAsMissedBeforeMatch) {
  // lab_poses is in no catalogue: the recorder finds it by discovery, after its writer began.
  const auto* descriptor = idl::find_descriptor("mitori::perception::ObjectPose");
  ASSERT_NE(descriptor, nullptr);
  const auto blobs = mesh::DynamicType::blobs_of(*descriptor);
  const auto policies = shipped_qos().profiles.resolve("state_stream", qos::Role::kWriter);
  mesh::RawWriter writer(participant_, blobs, "lab_poses", mesh::make_qos(policies, qos::Role::kWriter));
  const auto type = mesh::DynamicType::from_blobs(participant_, blobs, 2s);
  const auto sample = [&](uint64_t seq) {
    const nlohmann::ordered_json v = {{"object_id", "peg"}, {"header", {{"seq", seq}}}};
    return dyn::encode(*type->type(), v, dyn::default_encoding(*type->type())).bytes;
  };
  for (uint64_t seq = 1; seq <= 5; ++seq) ASSERT_TRUE(writer.write(sample(seq)));  // nobody listens yet
  const std::string bag = file("late.mcap");
  const pid_t rec = start("record", {"record", "-o", bag, "lab_poses"});
  wait_recorder_matched("record", "lab_poses");
  // The recorder's side of the match is logged; the writer's may come a moment later.
  ASSERT_TRUE(mesh::wait_until([&] { return writer.matched_readers() > 0; }, 10s));
  for (uint64_t seq = 6; seq <= 8; ++seq) ASSERT_TRUE(writer.write(sample(seq)));
  EXPECT_TRUE(wait_recorded("record", 3)) << processes_.log_of("record");
  processes_.signal(rec, SIGINT);
  EXPECT_EQ(processes_.wait_exit(rec, 10s), 0) << "missed before match is not loss\n" << processes_.log_of("record");
  EXPECT_THAT(processes_.log_of("record"), HasSubstr("5 sample(s) missed before match"));
  EXPECT_THAT(processes_.log_of("record"), ::testing::Not(HasSubstr("LOST")));
  auto [info_rc, info] = run("bag_info", {"bag", "info", bag, "--json"});
  ASSERT_EQ(info_rc, 0) << info;
  const auto j = nlohmann::json::parse(info);
  EXPECT_EQ(j["channels"][0]["count"], 3);
  EXPECT_EQ(j["channels"][0]["lost"], 0);
  EXPECT_EQ(j["channels"][0]["missed_before_match"], 5);
  auto [text_rc, text] = run("bag_info_text", {"bag", "info", bag});
  EXPECT_THAT(text, HasSubstr("before match: 5 sample(s)"));
}

TEST_F(Tools, AStateTopicsNumberGapsAreNotLossAndRecordAndHzAgree) {
  // contact_state is published on change with the camera frame it began in as header.seq.
  mesh::Writer<mitori_task_ContactState> writer(participant_, "contact_state");
  const auto state = [](uint64_t frame) {
    mitori_task_ContactState c{};
    std::snprintf(c.grasped_object_id, sizeof c.grasped_object_id, "peg");
    std::snprintf(c.environment_object_id, sizeof c.environment_object_id, "holed_block");
    c.header.seq = frame;
    c.header.stamp_ns = 1000 + static_cast<int64_t>(frame);
    return c;
  };
  const std::string bag = file("states.mcap");
  const pid_t rec = start("record", {"record", "-o", bag, "contact_state", "--fail-on-loss"});
  const pid_t hz = start("hz", {"hz", "contact_state", "--json", "--report", "0.5", "--duration", "30"});
  wait_recorder_matched("record", "contact_state");
  ASSERT_TRUE(writer.wait_for_readers(2, 10s));
  for (uint64_t frame : {12u, 40u, 41u, 97u, 130u, 131u}) ASSERT_TRUE(writer.write(state(frame)));
  EXPECT_TRUE(wait_recorded("record", 6)) << processes_.log_of("record");
  EXPECT_TRUE(wait_log("hz", "\"total\":6")) << processes_.log_of("hz");
  processes_.signal(rec, SIGINT);
  processes_.signal(hz, SIGINT);
  EXPECT_EQ(processes_.wait_exit(rec, 10s), 0) << processes_.log_of("record");
  EXPECT_EQ(processes_.wait_exit(hz, 10s), 0) << processes_.log_of("hz");
  EXPECT_THAT(processes_.log_of("record"), ::testing::Not(HasSubstr("LOST")));
  const auto reports = json_lines(processes_.log_of("hz"));
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.back()["lost"], 0);
  auto [info_rc, info] = run("bag_info", {"bag", "info", bag, "--json"});
  ASSERT_EQ(info_rc, 0) << info;
  EXPECT_EQ(nlohmann::json::parse(info)["channels"][0]["lost"], 0);
  // Latched: a tool started after the changes is given the current state at once.
  auto [echo_rc, echo] = run("echo_late", {"echo", "contact_state", "--once"});
  EXPECT_EQ(echo_rc, 0) << echo;
  const auto late = json_lines(echo);
  ASSERT_EQ(late.size(), 1u) << echo;
  EXPECT_EQ(late[0]["header"]["seq"], 131);
}

TEST_F(Tools, RecordingsSplitBySizeIntoFilesThatAreEachComplete) {
  mesh::Writer<mitori_perception_ObjectPose> writer(participant_, "object_poses");
  const std::string bag = file("split.mcap");
  const pid_t rec = start("record", {"record", "-o", bag, "object_poses", "--split-size", "20000", "--chunk-size",
                                     "4096", "--compression", "none"});
  wait_recorder_matched("record", "object_poses");
  ASSERT_TRUE(writer.wait_for_readers(1, 10s)) << "the writer's side of the match";
  // About 60 KB of samples in two halves; the second is written once the first has made the
  // recorder start a new file, so the split is seen whatever the batching.
  write_recorded(writer, 0, 200, "record");
  ASSERT_TRUE(mesh::wait_until([&] { return std::filesystem::exists(file("split_0001.mcap")); }, 10s))
      << processes_.log_of("record");
  write_recorded(writer, 200, 400, "record");
  ASSERT_TRUE(wait_recorded("record", 400)) << processes_.log_of("record");
  processes_.signal(rec, SIGINT);
  ASSERT_EQ(processes_.wait_exit(rec, 10s), 0) << processes_.log_of("record");
  uint64_t total = 0;
  int files = 0;
  for (int i = 0;
       std::filesystem::exists(file("split_" + std::string(i < 10 ? "000" : "00") + std::to_string(i) + ".mcap"));
       ++i) {
    mcap::Reader r(file("split_" + std::string(i < 10 ? "000" : "00") + std::to_string(i) + ".mcap"));
    EXPECT_TRUE(r.indexed()) << i;
    ASSERT_TRUE(r.statistics());
    total += r.statistics()->message_count;
    ++files;
  }
  EXPECT_GE(files, 2);
  EXPECT_EQ(total, 400u);
}

TEST_F(Tools, RecordKeepsAnExistingRecordingAndSaysWhenItFoundNothingToRecord) {
  const std::string kept = file("kept.mcap");
  std::ofstream(kept) << "a lab's recording";
  auto [rc, log] = run("record_kept", {"record", "--all", "-o", kept, "--duration", "1", "-q"});
  EXPECT_EQ(rc, 1);
  EXPECT_THAT(log, HasSubstr(kept + " (17 bytes) exists: --overwrite replaces it"));
  std::string text;
  std::getline(std::ifstream(kept), text);
  EXPECT_EQ(text, "a lab's recording") << "refused before anything was opened";

  // Asked to: replaced. Nothing on the domain: said while it looks, and at the end as a failure.
  std::tie(rc, log) =
      run("record_empty", {"record", "--all", "-o", kept, "--overwrite", "--wait", "0.5", "--duration", "2", "-q"});
  EXPECT_EQ(rc, 1) << log;
  EXPECT_THAT(log, HasSubstr("no topic to record after 0.5 s on domain " + std::to_string(test_domain())));
  EXPECT_THAT(log, HasSubstr("nothing recorded: no topic was found"));
  std::getline(std::ifstream(kept), text);
  EXPECT_NE(text, "a lab's recording");

  // A split recording is refused when any numbered part of that name is there.
  std::ofstream(file("split_0003.mcap")) << "part";
  std::tie(rc, log) =
      run("record_split", {"record", "--all", "-o", file("split.mcap"), "--split-size", "100000", "--duration", "1"});
  EXPECT_EQ(rc, 1);
  EXPECT_THAT(log, HasSubstr(file("split_0003.mcap") + " (4 bytes) exists"));
}

TEST_F(Tools, DeployVerifyIsNotFooledByHealthThatIsNotTheServicesOwn) {
  // What `mitori play` of an old recording (or any other program) would publish: the arm
  // running, pid 31337, on the deployment's host. Health is latched: one sample stays.
  const std::string file_path = file("one_arm.yaml");
  std::ofstream(file_path) << "mitori_deployment: 1\nname: one_arm\ndomain: " << test_domain()
                           << "\nhosts:\n  - name: local\n    interface: lo\n    address: 127.0.0.1\n"
                              "    multicast: false\n    services:\n      - {name: arm, program: arm}\n";
  mesh::Writer<mitori_system_Health> writer(participant_, "health");
  mitori_system_Health h{};
  std::snprintf(h.service, sizeof h.service, "arm");
  std::snprintf(h.host, sizeof h.host, "local");
  h.pid = 31337;
  h.state = mitori_system_SERVICE_RUNNING;
  h.header.seq = 1;
  ASSERT_TRUE(writer.write(h));
  std::string dds_config = std::getenv("CYCLONEDDS_URI");
  if (dds_config.rfind("file://", 0) == 0) dds_config = dds_config.substr(7);
  auto [rc, out] = run("verify", {"deploy", "verify", file_path, "--host", "local", "--dds-config", dds_config,
                                  "--timeout", "3", "--listen", "0.5"});
  EXPECT_EQ(rc, 1) << out;
  EXPECT_THAT(out, HasSubstr("its health names pid 31337 but comes from"));
  EXPECT_THAT(out, HasSubstr("replayed, or not the service's own"));
}

TEST_F(Tools, BadInputGivesAClearMessageAndANonZeroExit) {
  auto [echo_rc, echo] = run("echo_unknown", {"echo", "no_such_topic", "--wait", "1"});
  EXPECT_EQ(echo_rc, 1);
  EXPECT_THAT(echo, HasSubstr("no writer on topic 'no_such_topic'"));

  // A writer that advertises no type information (an idlc -t build): echo says so; record
  // still takes its bytes, by type name, without a schema.
  mesh::RawWriter untyped(participant_, mesh::TypeBlobs{"lab::Untyped", {}, {}, false}, "untyped",
                          RawCollector::reliable_keep_all());
  auto [u_rc, u_out] = run("echo_untyped", {"echo", "untyped", "--wait", "3"});
  EXPECT_EQ(u_rc, 1);
  EXPECT_THAT(u_out, HasSubstr("advertise no XTypes type information, so the type cannot be discovered"));

  auto [pub_rc, pub] = run("pub_unknown", {"pub", "no_such_topic", "{}"});
  EXPECT_EQ(pub_rc, 1);
  EXPECT_THAT(pub, HasSubstr("is not a topic of the mesh"));

  const std::string bag = file("good.mcap");
  ASSERT_EQ(record_poses(bag, 50).size(), 50u);
  const auto size = std::filesystem::file_size(bag);
  const std::string cut = file("cut.mcap");
  std::filesystem::copy_file(bag, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, size / 2);
  auto [cut_rc, cut_out] = run("cat_cut", {"bag", "info", cut});
  EXPECT_NE(cut_rc, 0);
  EXPECT_THAT(cut_out, HasSubstr("recover"));

  const std::string garbage = file("garbage.mcap");
  std::ofstream(garbage) << "this is not an mcap file at all, just text\n";
  auto [g_rc, g_out] = run("play_garbage", {"play", garbage, "--no-keyboard"});
  EXPECT_EQ(g_rc, 1) << g_out;
  EXPECT_THAT(g_out, HasSubstr("garbage.mcap"));

  // A full disk: the recorder says so and exits non-zero.
  mesh::Writer<mitori_perception_ObjectPose> writer(participant_, "object_poses");
  const pid_t rec = start("record_full", {"record", "-o", "/dev/full", "object_poses", "--flush", "0.1"});
  ASSERT_TRUE(writer.wait_for_readers(1, 10s));
  for (uint32_t i = 0; i < 20; ++i) EXPECT_TRUE(writer.write(pose(i)));
  const auto rc = processes_.wait_exit(rec, 10s);
  EXPECT_EQ(rc, 1);
  EXPECT_THAT(processes_.log_of("record_full"), HasSubstr("No space left on device"));
}

}  // namespace
}  // namespace mitori
