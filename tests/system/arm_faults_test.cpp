// The arm service's safety as processes: the arm, one or more commanders (tests/support/
// arm_commander.cpp, each a process the test can kill) and a probe on arm_state.
//   - a commander killed while the arm moves: the arm holds within 3 cycles and stays still;
//   - streams of stale, NaN and out-of-limit setpoints move nothing, each counted by reason;
//   - exclusive ownership: a weaker second commander is ignored, a stronger one takes over,
//     and when it dies the first has the arm again.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <condition_variable>
#include <fstream>
#include <mutex>
#include <vector>

#include "mitori/mesh/mesh.hpp"
#include "mitori/robot/arm_model.hpp"
#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;

constexpr uint32_t kHolding = 0x10;

class ArmFaults : public ::testing::Test {
 protected:
  ArmFaults()
      : scratch_("arm_faults"),
        participant_(testing::test_domain(), testing::shipped_qos()),
        states_(participant_, "arm_state"),
        setpoint_probe_(participant_, "arm_setpoint"),
        dispatcher_(participant_),
        processes_(scratch_.path() / "logs") {
    dispatcher_.on_data<mitori_control_ArmState>(states_, [this](const auto& s, const auto&) {
      std::lock_guard lock(mutex_);
      received_.push_back(s);
      cv_.notify_all();
    });
    dispatcher_.start();
  }
  ~ArmFaults() override { dispatcher_.stop(); }

  void TearDown() override {
    if (HasFailure())
      for (const auto& name : started_) std::cerr << "---- " << name << " log ----\n" << processes_.log_of(name);
  }

  pid_t start_arm() {
    started_.push_back("arm");
    const pid_t pid = processes_.spawn("arm", {MITORI_ARM_BIN, "--domain", std::to_string(testing::test_domain())});
    EXPECT_TRUE(wait_for([](const auto& s) { return s.stamp.seq > 50; }, 15s)) << "no arm state";
    return pid;
  }
  pid_t start_commander(const std::string& name, std::vector<std::string> args, int strength = 0) {
    std::vector<std::string> argv{MITORI_ARM_COMMANDER_BIN, "--domain", std::to_string(testing::test_domain())};
    if (strength != 0) {
      const auto file = scratch_.path() / (name + "-qos.yaml");
      std::ofstream(file) << "version: 1\nprofiles:\n  control_command:\n    writer: {ownership_strength: " << strength
                          << "}\n";
      argv.insert(argv.end(), {"--qos-overrides", file.string()});
    }
    argv.insert(argv.end(), args.begin(), args.end());
    started_.push_back(name);
    return processes_.spawn(name, argv);
  }
  void kill_now(pid_t pid) {
    processes_.signal(pid, SIGKILL);
    ASSERT_TRUE(processes_.wait_exit(pid, 5s).has_value());
  }

  bool wait_for(const std::function<bool(const mitori_control_ArmState&)>& pred, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return !received_.empty() && pred(received_.back()); });
  }
  mitori_control_ArmState latest() {
    std::lock_guard lock(mutex_);
    return received_.back();
  }
  std::vector<mitori_control_ArmState> since(uint64_t seq) {
    std::lock_guard lock(mutex_);
    std::vector<mitori_control_ArmState> out;
    for (const auto& s : received_)
      if (s.stamp.seq > seq) out.push_back(s);
    return out;
  }
  // Joint 1 of a state, as an offset from the preferred posture.
  double offset(const mitori_control_ArmState& s) const { return s.joint_position_rad[0] - preferred_[0]; }
  bool wait_offset(double expected, std::chrono::milliseconds timeout) {
    return wait_for([&](const auto& s) { return std::abs(offset(s) - expected) < 1e-6; }, timeout);
  }

  testing::ScratchDir scratch_;
  mesh::Participant participant_;
  mesh::Reader<mitori_control_ArmState> states_;
  mesh::Reader<mitori_control_ArmSetpoint> setpoint_probe_;  // counts the commanders on the mesh
  mesh::Dispatcher dispatcher_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<mitori_control_ArmState> received_;
  std::vector<std::string> started_;
  const robot::Joints preferred_ = robot::ArmModel::pa10().preferred_rad;
  testing::ProcessGroup processes_;  // last: the children go first
};

TEST_F(ArmFaults, ACommanderKilledMidMotionMakesTheArmHoldWithinThreeCycles) {
  start_arm();
  const pid_t commander = start_commander("commander", {"--amplitude-rad", "0.1", "--frequency-hz", "1"});
  ASSERT_TRUE(wait_for(
      [](const auto& s) { return !(s.limit_flags & kHolding) && std::abs(s.joint_velocity_rad_s[0]) > 0.2; }, 15s))
      << "the arm never moved";
  const uint64_t before = latest().stamp.seq;
  kill_now(commander);
  ASSERT_TRUE(wait_for([](const auto& s) { return (s.limit_flags & kHolding) != 0; }, 5s));
  const uint64_t held = latest().stamp.seq;
  ASSERT_TRUE(wait_for([&](const auto& s) { return s.stamp.seq >= held + 50; }, 5s));  // holding states to look at

  // The last cycle that took a setpoint, and the first that held: at most 3 cycles apart (fewer
  // when the probe, best effort as every control-stream reader, missed the state of the last).
  const auto states = since(before);
  ASSERT_FALSE(states.empty());
  size_t last_taken = 0, first_held = states.size();
  for (size_t i = 1; i < states.size(); ++i)
    if (states[i].last_setpoint_seq != states[i - 1].last_setpoint_seq) last_taken = i;
  for (size_t i = last_taken; i < states.size(); ++i)
    if (states[i].limit_flags & kHolding) {
      first_held = i;
      break;
    }
  ASSERT_LT(first_held, states.size());
  EXPECT_LE(states[first_held].stamp.seq - states[last_taken].stamp.seq, 3u);
  EXPECT_GT(std::abs(states[last_taken].joint_velocity_rad_s[0]), 0.05) << "not moving when killed";
  for (size_t i = first_held; i < states.size(); ++i) {
    EXPECT_EQ(states[i].joint_position_rad[0], states[first_held].joint_position_rad[0]) << "moved while holding";
    EXPECT_EQ(states[i].joint_velocity_rad_s[0], 0.0);
  }
  std::printf("held %llu cycles after the last setpoint, %zu holding states seen\n",
              static_cast<unsigned long long>(states[first_held].stamp.seq - states[last_taken].stamp.seq),
              states.size() - first_held);
}

TEST_F(ArmFaults, StaleNanAndOutOfLimitStreamsMoveNothing) {
  start_arm();
  const mitori_control_ArmState rest = latest();
  const std::pair<const char*, mitori_control_SetpointRejection> kinds[] = {
      {"stale", mitori_control_REJECTED_STALE},
      {"nan", mitori_control_REJECTED_NON_FINITE},
      {"limit", mitori_control_REJECTED_OUT_OF_LIMITS}};
  uint64_t rejected = rest.setpoints_rejected;
  for (const auto& [bad, reason] : kinds) {
    const uint64_t from = latest().stamp.seq;
    const pid_t commander = start_commander(std::string("bad-") + bad, {"--bad", bad, "--offset-rad", "0.05"});
    // Half a second of them: about 250 setpoints.
    ASSERT_TRUE(wait_for([&](const auto& s) { return s.setpoints_rejected >= rejected + 200; }, 15s)) << bad;
    kill_now(commander);
    const auto after = latest();
    EXPECT_EQ(after.last_rejection, reason) << bad;
    rejected = after.setpoints_rejected;
    for (const auto& s : since(from)) {
      for (int j = 0; j < robot::kJoints; ++j)
        ASSERT_EQ(s.joint_position_rad[j], rest.joint_position_rad[j]) << bad << ": joint " << j + 1 << " moved";
      EXPECT_TRUE(s.limit_flags & kHolding) << bad;
    }
  }
}

TEST_F(ArmFaults, OnlyTheStrongestCommanderOwnsTheArm) {
  start_arm();
  start_commander("first", {"--offset-rad", "0.05"});  // the profile's strength, 10
  ASSERT_TRUE(wait_offset(0.05, 15s)) << offset(latest());
  start_commander("weaker", {"--offset-rad", "-0.05"}, 5);
  // Both commanders on the mesh, then 250 arm cycles (half a second) in which the weaker one,
  // were it owner, would have moved joint 1 away from the first's target.
  ASSERT_TRUE(setpoint_probe_.wait_for_writers(2, 15s)) << "the weaker commander never appeared";
  const uint64_t both = latest().stamp.seq;
  ASSERT_TRUE(wait_for([&](const auto& s) { return s.stamp.seq >= both + 250; }, 15s));
  for (const auto& s : since(both)) ASSERT_NEAR(offset(s), 0.05, 1e-6) << "a weaker commander moved the arm";
  const pid_t stronger = start_commander("stronger", {"--offset-rad", "0.15"}, 20);
  EXPECT_TRUE(wait_offset(0.15, 15s)) << "the stronger commander did not take over: " << offset(latest());
  // Its liveliness (20 ms lease) goes with it; the first, still the strongest alive, has the arm.
  kill_now(stronger);
  EXPECT_TRUE(wait_offset(0.05, 15s)) << "ownership did not fall back: " << offset(latest());
}

}  // namespace
}  // namespace mitori
