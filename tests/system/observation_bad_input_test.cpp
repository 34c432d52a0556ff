// Bad input to the observation services, each service a process of its own on an isolated
// domain: frames of the wrong size or with unusable intrinsics, poses with NaN, a non-unit
// quaternion, an unknown object id or a negative fit error, and a model file that does not
// load. Each is rejected and counted on the health topic with what was wrong, the log names
// it, and the service runs on: good input is used again afterwards, and a fixed model file is
// picked up without a restart.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <regex>
#include <span>
#include <vector>

#include "mitori/bridge/geometry.hpp"
#include "mitori/mesh/mesh.hpp"
#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The number in front of `what` in a health detail ("3 rejected"), or -1.
long count_of(const std::string& detail, const std::string& what) {
  std::smatch m;
  if (!std::regex_search(detail, m, std::regex("(\\d+) " + what))) return -1;
  return std::stol(m[1].str());
}

// A depth frame of camera0 with sane intrinsics, every pixel at the same depth; `values` depth
// values (width * height unless a test wants a wrong size).
struct Frame {
  Frame(uint32_t width, uint32_t height, size_t values, uint64_t seq) : depth(values, 800) {
    idl::copy_bounded(sample.camera_id, "camera0");
    idl::copy_bounded(sample.header.frame_id, "camera0_optical");
    sample.header.seq = seq;
    sample.header.stamp_ns = dds_time();
    sample.width = width;
    sample.height = height;
    sample.intrinsics = {0.8 * width, 0.8 * width, (width - 1) / 2.0, (height - 1) / 2.0};
    sample.depth_unit_m = 0.001f;
    sample.min_valid_m = 0.51f;
    sample.max_valid_m = 1.01f;
    idl::borrow_sequence(sample.depth, std::span<uint16_t>(depth));
  }
  Frame(const Frame&) = delete;  // the sample points into depth
  Frame& operator=(const Frame&) = delete;

  mitori_sensing_DepthFrame sample{};
  std::vector<uint16_t> depth;
};

// The service's default frame size.
constexpr uint32_t kWidth = 280, kHeight = 200;
// The services try a model file again every 5 s; the health that says so comes within 250 ms,
// the rest is room for a loaded machine.
constexpr long kRetryBoundMs = 7000;

mitori_perception_ObjectPose object_pose(const std::string& id, uint64_t seq, const Eigen::Vector3d& position_m) {
  mitori_perception_ObjectPose p{};
  idl::copy_bounded(p.object_id, id);
  idl::copy_bounded(p.header.frame_id, "world");
  p.header.seq = seq;
  p.header.stamp_ns = dds_time();
  p.role = id == "peg" ? mitori_perception_ROLE_GRASPED : mitori_perception_ROLE_ENVIRONMENT;
  Eigen::Isometry3d world_T_object = Eigen::Isometry3d::Identity();
  world_T_object.translation() = position_m;
  p.world_T_object = bridge::to_idl(world_T_object);
  p.fit_error_m = 0.0005;
  p.inlier_count = 200;
  return p;
}

class ObservationBadInput : public ::testing::Test {
 protected:
  ObservationBadInput()
      : scratch_("observation_bad_input"),
        participant_(testing::test_domain(), testing::shipped_qos()),
        health_(participant_, "health"),
        processes_(scratch_.path() / "logs") {}

  void TearDown() override {
    if (HasFailure())
      for (const auto& [pid, name] : started_) std::cerr << "---- " << name << " log ----\n" << processes_.log_of(name);
  }

  pid_t start(const char* binary, const std::string& name, const std::string& config_text) {
    const auto config = scratch_.path() / (name + ".yaml");
    std::ofstream(config) << config_text;
    const pid_t pid = processes_.spawn(name, {binary, "--domain", std::to_string(testing::test_domain()), "--name",
                                              name, "--config", config.string()});
    started_[pid] = name;
    return pid;
  }

  // A service started on the part pair <scratch>/models, the shipped pair with `file` (peg.off or
  // block.off) replaced by garbage. It comes up all the same, degraded, health and log
  // saying why.
  struct BrokenModel {
    pid_t pid;
    std::filesystem::path dir;
    std::string file, problem;
  };
  BrokenModel start_with_broken_model(const char* binary, const std::string& service, const std::string& file) {
    const auto dir = scratch_.path() / "models";
    std::filesystem::create_directories(dir);
    for (const char* name : {"peg.off", "block.off"})
      std::filesystem::copy_file(std::filesystem::path(MITORI_MODELS_DIR) / name, dir / name);
    std::ofstream(dir / file, std::ios::trunc) << "this is not a model\n";
    const BrokenModel broken{start(binary, service, "parts: " + dir.string() + "\n"), dir, file,
                             (dir / file).string() + ":1: expected the OFF header"};
    EXPECT_TRUE(wait_health(
        service, [](const auto& h) { return h.state == mitori_system_SERVICE_DEGRADED; }, 15s))
        << "not up and degraded: " << detail(service);
    EXPECT_THAT(detail(service), StartsWith("no model: " + broken.problem + "; "));
    EXPECT_THAT(processes_.log_of(service), HasSubstr(broken.problem + " ("));
    return broken;
  }

  // Puts the shipped file back in one step (rename, so the service never reads half of it) and
  // expects the service to load it within its retry period (5 s) without a restart.
  void repair_and_expect_reload(
      const std::string& service, const BrokenModel& broken, const std::function<void()>& meanwhile = [] {}) {
    const auto tmp = broken.dir / (broken.file + ".tmp");
    std::filesystem::copy_file(std::filesystem::path(MITORI_MODELS_DIR) / broken.file, tmp);
    std::filesystem::rename(tmp, broken.dir / broken.file);
    const auto fixed_at = Clock::now();
    const bool loaded = wait_health(
        service, [](const auto& h) { return std::string(h.detail).rfind("no model: ", 0) != 0; }, 10s, meanwhile);
    const auto took_ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - fixed_at).count();
    EXPECT_TRUE(loaded) << detail(service);
    EXPECT_LT(took_ms, kRetryBoundMs) << "the model was not tried again within the retry period";
    EXPECT_THAT(processes_.log_of(service), HasSubstr("models loaded: "));
    EXPECT_TRUE(processes_.running(broken.pid));
    std::printf("%s loaded the repaired model %lld ms after the fix\n", service.c_str(),
                static_cast<long long>(took_ms));
  }

  // Waits until the newest health sample of `service` satisfies `pred`, calling `meanwhile`
  // between looks (to keep input coming); false on timeout.
  bool wait_health(
      const std::string& service, const std::function<bool(const mitori_system_Health&)>& pred,
      std::chrono::milliseconds timeout, const std::function<void()>& meanwhile = [] {}) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      for (const auto& s : health_.take(20ms))
        if (s.valid()) newest_[s.data.service] = s.data;
      const auto it = newest_.find(service);
      if (it != newest_.end() && pred(it->second)) return true;
      if (Clock::now() >= deadline) return false;
      meanwhile();
    }
  }
  // The newest health sample's detail ("" before the first).
  std::string detail(const std::string& service) { return newest_[service].detail; }

  // Up (past configuring) and reporting.
  bool wait_up(const std::string& service) {
    return wait_health(
        service,
        [](const auto& h) {
          return h.state == mitori_system_SERVICE_RUNNING || h.state == mitori_system_SERVICE_DEGRADED;
        },
        15s);
  }

  // Until the rejections are `count` with `last` the last reason; at least `count` when
  // `repeat` keeps sending the input.
  bool wait_rejected(const std::string& service, long count, const std::string& last,
                     const std::function<void()>& repeat = nullptr) {
    return wait_health(
        service,
        [&](const auto& h) {
          const std::string d = h.detail;
          const long n = count_of(d, "rejected");
          return (repeat ? n >= count : n == count) && d.find("(last: " + last + ")") != std::string::npos;
        },
        10s, repeat ? repeat : [] {});
  }

  // The process is alive and still publishes health (three more heartbeats).
  void expect_running_on(pid_t pid, const std::string& service) {
    EXPECT_TRUE(processes_.running(pid)) << service << " exited";
    const uint64_t seq = newest_[service].header.seq;
    EXPECT_TRUE(wait_health(
        service, [&](const auto& h) { return h.header.seq >= seq + 3; }, 5s))
        << service << " stopped reporting";
  }

  // Still running at the end, then a clean stop on SIGINT: the bad input left it in order.
  void expect_running_on_then_clean_stop(pid_t pid, const std::string& service) {
    expect_running_on(pid, service);
    processes_.signal(pid, SIGINT);
    EXPECT_EQ(processes_.wait_exit(pid, 5s), 0);
  }

  testing::ScratchDir scratch_;
  mesh::Participant participant_;
  mesh::Reader<mitori_system_Health> health_;
  std::map<std::string, mitori_system_Health> newest_;
  std::map<pid_t, std::string> started_;
  testing::ProcessGroup processes_;  // last: the children go before the probe and the scratch dir
};

// Calls `send` now and again every `period`, for wait_health's `meanwhile`: input written
// before the service's reader has matched the test's writer is lost (the writer's side of the
// match comes first), so the first input of a test is repeated until the service shows it.
std::function<void()> every(std::chrono::milliseconds period, std::function<void()> send) {
  return [period, send = std::move(send), next = Clock::time_point{}]() mutable {
    if (Clock::now() < next) return;
    send();
    next = Clock::now() + period;
  };
}

// Good frames of the default size (the first ones are learnt as the background).
std::function<void()> good_frames(mesh::Writer<mitori_sensing_DepthFrame>& writer, uint64_t first_seq) {
  return every(100ms, [&writer, seq = first_seq]() mutable {
    const Frame f(kWidth, kHeight, kWidth * kHeight, seq++);
    static_cast<void>(writer.write(f.sample));
  });
}

TEST_F(ObservationBadInput, PerceptionRejectsCountsAndLogsBadFramesAndRunsOn) {
  const pid_t perception = start(MITORI_PERCEPTION_BIN, "perception", "camera_id: camera0\n");
  ASSERT_TRUE(wait_up("perception"));
  mesh::Writer<mitori_sensing_DepthFrame> frames(participant_, "depth_frames");
  ASSERT_TRUE(frames.wait_for_readers(1, 10s));
  // Good frames first, until one is processed: from then on every frame reaches the service.
  ASSERT_TRUE(wait_health(
      "perception", [](const auto& h) { return count_of(h.detail, "frames") >= 1; }, 10s, good_frames(frames, 100)))
      << detail("perception");

  struct Case {
    std::function<void(Frame&)> spoil;
    uint32_t width, height;
    size_t values;
    std::string why;
  };
  const std::vector<Case> cases = {
      {[](Frame&) {}, 4, 3, 10, "4x3 but 10 depth values"},
      {[](Frame& f) { f.sample.intrinsics.fx = 0; }, 4, 3, 12, "intrinsics fx 0.000000, fy 3.200000"},
      {[](Frame& f) { f.sample.intrinsics.cx = kNaN; }, 4, 3, 12, "non-finite intrinsics"},
      {[](Frame& f) { f.sample.depth_unit_m = 0; }, 4, 3, 12, "depth unit 0.000000"},
  };
  // One at a time: the reader keeps only a camera's newest frame.
  long processed = -1;
  for (size_t i = 0; i < cases.size(); ++i) {
    Frame f(cases[i].width, cases[i].height, cases[i].values, i + 1);
    cases[i].spoil(f);
    ASSERT_TRUE(frames.write(f.sample));
    EXPECT_TRUE(wait_rejected("perception", static_cast<long>(i + 1), cases[i].why)) << detail("perception");
    if (i == 0) processed = count_of(detail("perception"), "frames");  // the good frames before
    EXPECT_EQ(count_of(detail("perception"), "frames"), processed) << "a bad frame was processed";
  }
  EXPECT_EQ(newest_["perception"].state, mitori_system_SERVICE_DEGRADED);
  // The log says what was wrong (the first rejection of each kind at once).
  EXPECT_THAT(processes_.log_of("perception"), HasSubstr("depth frame 1 rejected (1 so far): 4x3 but 10 depth values"));
  expect_running_on(perception, "perception");

  // Good frames are processed again, and none is rejected.
  EXPECT_TRUE(wait_health(
      "perception", [&](const auto& h) { return count_of(h.detail, "frames") >= processed + 3; }, 10s,
      good_frames(frames, 200)))
      << detail("perception");
  EXPECT_EQ(count_of(detail("perception"), "rejected"), 4) << detail("perception");
  expect_running_on_then_clean_stop(perception, "perception");
}

TEST_F(ObservationBadInput, PerceptionRunsOnWithoutAModelAndLoadsItOnceFixed) {
  const auto broken = start_with_broken_model(MITORI_PERCEPTION_BIN, "perception", "peg.off");
  ASSERT_FALSE(HasFailure());
  EXPECT_THAT(processes_.log_of("perception"), HasSubstr(broken.problem + " (frames are rejected until it loads"));

  // Frames are rejected and counted while the model is missing.
  mesh::Writer<mitori_sensing_DepthFrame> frames(participant_, "depth_frames");
  ASSERT_TRUE(frames.wait_for_readers(1, 10s));
  const auto good = good_frames(frames, 1);
  ASSERT_TRUE(wait_rejected("perception", 1, "no model", good)) << detail("perception");
  EXPECT_THAT(detail("perception"), HasSubstr("0 frames"));
  EXPECT_THAT(processes_.log_of("perception"), HasSubstr("rejected (1 so far): no model: " + broken.problem));
  expect_running_on(broken.pid, "perception");

  // Fixed in place: loaded, and the frames are processed.
  repair_and_expect_reload("perception", broken, good);
  EXPECT_TRUE(wait_health(
      "perception", [](const auto& h) { return count_of(h.detail, "frames") >= 1; }, 10s, good))
      << detail("perception");
  expect_running_on_then_clean_stop(broken.pid, "perception");
}

TEST_F(ObservationBadInput, TaskRecognitionRejectsCountsAndLogsBadPosesAndRunsOn) {
  const pid_t recognition = start(MITORI_TASK_RECOGNITION_BIN, "task_recognition", "task_id: bad_input\n");
  ASSERT_TRUE(wait_up("task_recognition"));
  mesh::Writer<mitori_perception_ObjectPose> poses(participant_, "object_poses");
  ASSERT_TRUE(poses.wait_for_readers(1, 10s));
  const Eigen::Vector3d above_block_m(0, 0, 0.2);
  const auto pair_of_frame = [&](uint64_t seq) {
    return [&poses, seq, above_block_m] {
      static_cast<void>(poses.write(object_pose("peg", seq, above_block_m)));
      static_cast<void>(poses.write(object_pose("holed_block", seq, Eigen::Vector3d::Zero())));
    };
  };
  // A good pair first, until it is used: from then on every pose reaches the service.
  ASSERT_TRUE(wait_health(
      "task_recognition", [](const auto& h) { return count_of(h.detail, "pose pairs") >= 1; }, 10s,
      every(1s, pair_of_frame(1))))
      << detail("task_recognition");

  struct Case {
    mitori_perception_ObjectPose pose;
    std::string why;
  };
  std::vector<Case> cases = {
      {object_pose("screwdriver", 2, above_block_m), "unknown object id 'screwdriver'"},
      {object_pose("peg", 3, {kNaN, 0, 0.2}), "peg seq 3 has a non-finite value"},
      {object_pose("peg", 4, above_block_m), "peg seq 4 has a quaternion of length 2.000000, not 1"},
      {object_pose("holed_block", 5, Eigen::Vector3d::Zero()), "holed_block seq 5 has fit error -0.001000"},
  };
  cases[2].pose.world_T_object.orientation = {1, 1, 1, 1};
  cases[3].pose.fit_error_m = -0.001;
  const long pairs = count_of(detail("task_recognition"), "pose pairs");
  for (size_t i = 0; i < cases.size(); ++i) {
    ASSERT_TRUE(poses.write(cases[i].pose));
    EXPECT_TRUE(wait_rejected("task_recognition", static_cast<long>(i + 1), cases[i].why))
        << detail("task_recognition");
    EXPECT_EQ(count_of(detail("task_recognition"), "pose pairs"), pairs) << "a bad pose was paired";
  }
  EXPECT_EQ(newest_["task_recognition"].state, mitori_system_SERVICE_DEGRADED);
  // The log says what was wrong (one report every 2 s at most, with the count since the last).
  EXPECT_THAT(processes_.log_of("task_recognition"),
              HasSubstr("rejected object pose: unknown object id 'screwdriver' (1 rejected"));
  expect_running_on(recognition, "task_recognition");

  // A good pair of one frame is used again.
  pair_of_frame(10)();
  EXPECT_TRUE(wait_health(
      "task_recognition", [&](const auto& h) { return count_of(h.detail, "pose pairs") == pairs + 1; }, 10s))
      << detail("task_recognition");
  EXPECT_EQ(count_of(detail("task_recognition"), "rejected"), 4) << detail("task_recognition");
  expect_running_on_then_clean_stop(recognition, "task_recognition");
}

TEST_F(ObservationBadInput, TaskRecognitionRunsOnWithoutAModelAndLoadsItOnceFixed) {
  // Not a setup error any more: the service comes up.
  const auto broken = start_with_broken_model(MITORI_TASK_RECOGNITION_BIN, "task_recognition", "block.off");
  ASSERT_FALSE(HasFailure());
  EXPECT_THAT(processes_.log_of("task_recognition"),
              HasSubstr(broken.problem + " (object poses are rejected until it loads"));

  // Poses are rejected and counted while the model is missing.
  mesh::Writer<mitori_perception_ObjectPose> poses(participant_, "object_poses");
  ASSERT_TRUE(poses.wait_for_readers(1, 10s));
  const auto pose = [&poses] { static_cast<void>(poses.write(object_pose("peg", 1, {0, 0, 0.2}))); };
  ASSERT_TRUE(wait_rejected("task_recognition", 1, "no model", every(1s, pose))) << detail("task_recognition");
  EXPECT_THAT(processes_.log_of("task_recognition"), HasSubstr("rejected object pose: no model: " + broken.problem));
  expect_running_on(broken.pid, "task_recognition");

  // Fixed in place: loaded without any pose coming, then pairs are used.
  repair_and_expect_reload("task_recognition", broken);
  ASSERT_TRUE(poses.write(object_pose("peg", 2, {0, 0, 0.2})));
  ASSERT_TRUE(poses.write(object_pose("holed_block", 2, Eigen::Vector3d::Zero())));
  EXPECT_TRUE(wait_health(
      "task_recognition", [](const auto& h) { return count_of(h.detail, "pose pairs") == 1; }, 10s))
      << detail("task_recognition");
  expect_running_on_then_clean_stop(broken.pid, "task_recognition");
}

}  // namespace
}  // namespace mitori
