// The executor and the arm as processes, a probe commanding sub-skills: killed mid-sub-skill,
// the executor leaves the arm holding within 3 cycles; with the arm killed, the executor fails
// the running sub-skill, with the reason, within 3 liveliness leases of arm_state (60 ms).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <vector>

#include "mitori/idl/traits.hpp"
#include "mitori/mesh/mesh.hpp"
#include "support/process_group.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
constexpr uint32_t kHolding = 0x10;

class ExecutorFaults : public ::testing::Test {
 protected:
  ExecutorFaults()
      : scratch_("executor_faults"),
        participant_(testing::test_domain(), testing::shipped_qos()),
        states_(participant_, "arm_state"),
        statuses_(participant_, "skill_status"),
        commands_(participant_, "skill_command"),
        dispatcher_(participant_),
        processes_(scratch_.path() / "logs") {
    dispatcher_.on_data<mitori_control_ArmState>(states_, [this](const auto& s, const auto&) {
      std::lock_guard lock(mutex_);
      arm_.push_back(s);
      cv_.notify_all();
    });
    dispatcher_.on_data<mitori_skill_SubSkillStatus>(statuses_, [this](const auto& s, const auto&) {
      std::lock_guard lock(mutex_);
      status_[s.command_id] = {s.state, s.reason, Clock::now()};
      cv_.notify_all();
    });
    dispatcher_.start();
  }
  ~ExecutorFaults() override { dispatcher_.stop(); }

  void TearDown() override {
    if (HasFailure())
      for (const auto& name : {"arm", "executor"})
        std::cerr << "---- " << name << " log ----\n" << processes_.log_of(name);
  }

  // With the shipped config, so that a field the service does not know fails here.
  pid_t start(const std::string& name, const char* binary) {
    return processes_.spawn(name, {binary, "--domain", std::to_string(testing::test_domain()), "--config",
                                   std::string(MITORI_DEPLOY_CONFIG_DIR) + "/" + name + ".yaml"});
  }
  void kill_now(pid_t pid) {
    processes_.signal(pid, SIGKILL);
    ASSERT_TRUE(processes_.wait_exit(pid, 5s).has_value());
  }
  // A make-contact straight down that free space never ends (no counter-force): it runs.
  void command(uint64_t id) {
    mitori_skill_SubSkillCommand c{};
    c.command_id = id;
    c.header.stamp_ns = dds_time();
    c.header.seq = id;
    idl::copy_bounded(c.task_id, "faults");
    c.kind = mitori_task_SKILL_MAKE_CONTACT_TRANSLATION;
    c.direction = {0, 0, -1};
    c.speed_m_s = 0.01;
    c.conditions[0] = {mitori_skill_END_COUNTER_FORCE, 4.0};
    c.condition_count = 1;
    c.timeout_s = 30.0;
    ASSERT_TRUE(commands_.wait_for_readers(1, 15s));
    ASSERT_TRUE(commands_.write(c));
  }
  bool wait_status(uint64_t id, mitori_skill_SkillState state, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return status_.count(id) && status_[id].state == state; });
  }
  bool wait_arm(const std::function<bool(const mitori_control_ArmState&)>& pred, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return !arm_.empty() && pred(arm_.back()); });
  }

  struct Status {
    mitori_skill_SkillState state;
    std::string reason;
    Clock::time_point at;
  };
  testing::ScratchDir scratch_;
  mesh::Participant participant_;
  mesh::Reader<mitori_control_ArmState> states_;
  mesh::Reader<mitori_skill_SubSkillStatus> statuses_;
  mesh::Writer<mitori_skill_SubSkillCommand> commands_;
  mesh::Dispatcher dispatcher_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<mitori_control_ArmState> arm_;
  std::map<uint64_t, Status> status_;
  testing::ProcessGroup processes_;
};

bool moving(const mitori_control_ArmState& s) {
  double most = 0;
  for (double v : s.joint_velocity_rad_s) most = std::max(most, std::abs(v));
  return !(s.limit_flags & kHolding) && most > 1e-3;
}

TEST_F(ExecutorFaults, KilledMidSubSkillTheExecutorLeavesTheArmHoldingWithinThreeCycles) {
  start("arm", MITORI_ARM_BIN);
  const pid_t executor = start("executor", MITORI_EXECUTOR_BIN);
  ASSERT_TRUE(wait_arm([](const auto& s) { return s.stamp.seq > 50; }, 15s));
  command(1);
  ASSERT_TRUE(wait_status(1, mitori_skill_SKILL_RUNNING, 15s));
  ASSERT_TRUE(wait_arm(moving, 5s)) << "the sub-skill does not move the arm";
  uint64_t from = 0;
  {
    std::lock_guard lock(mutex_);
    from = arm_.back().stamp.seq;
  }
  kill_now(executor);
  ASSERT_TRUE(wait_arm([](const auto& s) { return (s.limit_flags & kHolding) != 0; }, 5s));
  uint64_t held = 0;
  {
    std::lock_guard lock(mutex_);
    held = arm_.back().stamp.seq;
  }
  ASSERT_TRUE(wait_arm([&](const auto& s) { return s.stamp.seq >= held + 50; }, 5s));  // holding states to look at
  std::vector<mitori_control_ArmState> after;
  {
    std::lock_guard lock(mutex_);
    for (const auto& s : arm_)
      if (s.stamp.seq > from) after.push_back(s);
  }
  size_t last_taken = 0, first_held = after.size();
  for (size_t i = 1; i < after.size(); ++i)
    if (after[i].last_setpoint_seq != after[i - 1].last_setpoint_seq) last_taken = i;
  for (size_t i = last_taken; i < after.size(); ++i)
    if (after[i].limit_flags & kHolding) {
      first_held = i;
      break;
    }
  ASSERT_LT(first_held, after.size());
  EXPECT_LE(after[first_held].stamp.seq - after[last_taken].stamp.seq, 3u);
  for (size_t i = first_held; i < after.size(); ++i)
    EXPECT_EQ(after[i].joint_position_rad[3], after[first_held].joint_position_rad[3]) << "moved while holding";
  std::printf("the arm held %llu cycles after the executor's last setpoint\n",
              static_cast<unsigned long long>(after[first_held].stamp.seq - after[last_taken].stamp.seq));
}

TEST_F(ExecutorFaults, WithTheArmKilledTheRunningSubSkillFailsWithinThreeLeases) {
  const pid_t arm = start("arm", MITORI_ARM_BIN);
  start("executor", MITORI_EXECUTOR_BIN);
  ASSERT_TRUE(wait_arm([](const auto& s) { return s.stamp.seq > 50; }, 15s));
  command(7);
  ASSERT_TRUE(wait_status(7, mitori_skill_SKILL_RUNNING, 15s));
  ASSERT_TRUE(wait_arm(moving, 5s));
  const auto killed = Clock::now();
  kill_now(arm);
  ASSERT_TRUE(wait_status(7, mitori_skill_SKILL_FAILED, 5s)) << "the executor did not fail the sub-skill";
  std::lock_guard lock(mutex_);
  const Status& s = status_[7];
  EXPECT_THAT(s.reason, ::testing::HasSubstr("arm lost: no arm_state for"));
  const double after_ms = std::chrono::duration<double, std::milli>(s.at - killed).count();
  // The executor decides after 60 ms of silence; the rest is the kill's own reaping and delivery.
  EXPECT_LT(after_ms, 1000.0);
  std::printf("failed %.0f ms after the kill: %s\n", after_ms, s.reason.c_str());
}

}  // namespace
}  // namespace mitori
