// The executor's session without DDS: what the service does between its readers and writers.
// Commands queue and run one after another against an ideal arm (the setpoint is the next
// state); a command waits for the arm's first state a while and then fails; a free start tares
// the fingertips; a silent arm fails the running sub-skill; progress is reported as it runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/executor/session.hpp"
#include "mitori/skill/kinds.hpp"

namespace mitori::executor {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;
using V = Eigen::Vector3d;

constexpr auto kPeriod = 2ms;

// A free move of the grasped object to `to` (task frame), ended at its target.
skill::SkillCommand move(const V& to) {
  skill::SkillCommand c;
  c.direction = V(0, 0, -1);
  c.target_position_m = to;
  c.speed_m_s = 0.01;
  c.timeout_s = 10;
  c.starts_free = true;
  skill::definition(c.kind).conditions(skill::Thresholds{}, c);
  return c;
}

class ExecutorSession : public ::testing::Test {
 protected:
  ExecutorSession() : session_(config()) {
    base_T_tcp_ = Eigen::Translation3d(0.55, 0, 0.2) * Eigen::AngleAxisd(M_PI, V::UnitX());
    q_.assign(config().hand.fingers.size(), robot::FingerJoints{0.5, 0.5, 0.5});
    w_.assign(q_.size(), spatial::Wrench::zero());
  }

  static SessionConfig config() {
    SessionConfig c;
    c.world_p_arm_base_m = V(-0.55, 0, 0);
    c.first_arm_state_ms = 100;
    c.arm_lost_after_ms = 60;
    c.progress_every_ms = 50;
    return c;
  }

  // Where the grasped object's origin is, task frame (the task is the world here).
  V object_position() const {
    return (Eigen::Translation3d(-0.55, 0, 0) * base_T_tcp_ * config().tcp_T_object).translation();
  }

  // One cycle: the arm reports where it is (when `arm`), the hand what it feels; the ideal arm
  // goes where it was sent.
  const SessionOutputs& cycle(bool arm = true) {
    now_ += kPeriod;
    SessionInputs in;
    if (arm) in.arm_base_T_tcp = &base_T_tcp_;
    HandReading hand{q_, w_};
    in.hand = &hand;
    const SessionOutputs& out = session_.step(in, now_);
    if (out.base_T_tcp_setpoint) base_T_tcp_ = *out.base_T_tcp_setpoint;
    for (const auto& s : out.statuses) statuses_.push_back(s);
    return out;
  }

  // Cycles until a final status or `limit` cycles.
  void run(int limit = 2000) {
    for (int i = 0; i < limit; ++i) {
      cycle();
      if (!statuses_.empty() && skill::is_final(statuses_.back().state) && !session_.running()) return;
    }
  }

  std::vector<skill::State> states() const {
    std::vector<skill::State> s;
    for (const auto& x : statuses_) s.push_back(x.state);
    return s;
  }

  Session session_;
  Clock::time_point now_{};
  Eigen::Isometry3d base_T_tcp_;
  std::vector<robot::FingerJoints> q_;
  std::vector<spatial::Wrench> w_;
  std::vector<skill::Status> statuses_;
};

TEST_F(ExecutorSession, ACommandRunsToItsEndWithProgressOnTheWay) {
  const V target = object_position() + V(0.004, 0, 0);
  EXPECT_EQ(session_.accept(1, move(target), now_).state, skill::State::kAccepted);
  run();
  ASSERT_FALSE(statuses_.empty());
  EXPECT_EQ(statuses_.front().state, skill::State::kRunning);
  EXPECT_EQ(statuses_.back().state, skill::State::kSucceeded) << statuses_.back().reason;
  EXPECT_EQ(statuses_.back().progress, 1.0);
  EXPECT_THAT(statuses_.back().reason, HasSubstr("at the demonstrated end"));
  // 4 mm at 10 mm/s: 0.4 s, a progress report every 50 ms in between, rising.
  std::vector<double> progress;
  for (const auto& s : statuses_)
    if (s.state == skill::State::kRunning) progress.push_back(s.progress);
  EXPECT_GE(progress.size(), 6u);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_LT((object_position() - target).norm(), 1e-4);
  EXPECT_EQ(session_.succeeded(), 1u);
}

TEST_F(ExecutorSession, CommandsRunOneAfterAnother) {
  const V first = object_position() + V(0.002, 0, 0);
  session_.accept(1, move(first), now_);
  session_.accept(2, move(first + V(0, 0.002, 0)), now_);
  run();
  run();
  std::vector<uint64_t> order;
  for (const auto& s : statuses_)
    if (s.state != skill::State::kRunning || order.empty() || order.back() != s.command_id)
      order.push_back(s.command_id);
  EXPECT_EQ(order, (std::vector<uint64_t>{1, 1, 2, 2}));  // running, succeeded, running, succeeded
  EXPECT_EQ(session_.succeeded(), 2u);
}

TEST_F(ExecutorSession, ACommandWaitsForTheArmsFirstStateAndThenFails) {
  session_.accept(7, move(V::Zero()), now_);
  for (int i = 0; i < 40; ++i) cycle(false);  // 80 ms: still waiting
  EXPECT_TRUE(statuses_.empty());
  for (int i = 0; i < 20; ++i) cycle(false);
  ASSERT_EQ(statuses_.size(), 1u);
  EXPECT_EQ(statuses_[0].state, skill::State::kFailed);
  EXPECT_THAT(statuses_[0].reason, HasSubstr("no arm state"));
}

TEST_F(ExecutorSession, AFreeStartTaresTheFingertips) {
  for (auto& w : w_) w.force_n = V(0, 0, 0.5);  // the peg's weight on each fingertip
  session_.accept(1, move(object_position() + V(0.003, 0, 0)), now_);
  run();
  EXPECT_TRUE(session_.tared());
  ASSERT_FALSE(statuses_.empty());
  EXPECT_EQ(statuses_.back().state, skill::State::kSucceeded);
  EXPECT_LT(statuses_.back().measured_wrench.force_n.norm(), 1e-9) << "the weight is tared away";
}

TEST_F(ExecutorSession, ASilentArmFailsTheRunningSubSkill) {
  session_.accept(1, move(object_position() + V(0.02, 0, 0)), now_);
  for (int i = 0; i < 10; ++i) cycle();
  ASSERT_TRUE(session_.running());
  for (int i = 0; i < 40 && session_.running(); ++i) cycle(false);
  EXPECT_FALSE(session_.running());
  ASSERT_FALSE(statuses_.empty());
  EXPECT_EQ(statuses_.back().state, skill::State::kFailed);
  EXPECT_THAT(statuses_.back().reason, HasSubstr("arm lost"));
  EXPECT_THAT(session_.summary(), HasSubstr("0 succeeded, 1 failed"));
}

}  // namespace
}  // namespace mitori::executor
