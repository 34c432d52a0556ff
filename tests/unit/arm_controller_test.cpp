// The arm service's cycle without DDS: a valid setpoint is followed within the limits; stale,
// future, expired, replayed, NaN, out-of-limit, unknown-mode and unreachable setpoints move
// nothing and are counted by reason; three cycles without a valid setpoint make the arm hold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mitori/arm/arm_controller.hpp"
#include "mitori/arm/arm_driver.hpp"

namespace mitori::arm {
namespace {

using robot::Rejection;
constexpr int64_t kPeriod = 2'000'000;

class ArmControllerTest : public ::testing::Test {
 protected:
  ArmControllerTest() : controller_(robot::ArmModel::pa10(0.15), robot::SetpointTiming{}) {
    start_.q_rad = controller_.model().preferred_rad;
    controller_.start(start_);
  }

  Setpoint joint_setpoint(const robot::Joints& q) {
    Setpoint s;
    s.seq = ++seq_;
    s.stamp_ns = now_;
    s.mode = Mode::kJointPosition;
    s.q_rad = q;
    return s;
  }
  CycleResult cycle(const Setpoint* s) {
    now_ += kPeriod;
    why_.clear();
    return controller_.cycle(s, now_, why_);
  }
  // Sent just before the cycle that takes it, as a commander in step with the arm does.
  CycleResult send(Setpoint s) {
    s.stamp_ns = now_ + kPeriod - 100'000;
    return cycle(&s);
  }

  ArmController controller_;
  robot::JointMotion start_;
  int64_t now_ = 1'000'000'000'000;
  uint64_t seq_ = 0;
  std::string why_;
};

TEST_F(ArmControllerTest, HoldsUntilTheFirstValidSetpoint) {
  const CycleResult r = cycle(nullptr);
  EXPECT_EQ(r.mode, Mode::kHold);
  EXPECT_TRUE(r.flags & kFlagHolding);
  EXPECT_EQ(r.command.q_rad, start_.q_rad);
}

TEST_F(ArmControllerTest, FollowsAValidJointSetpointAndHoldsThreeCyclesAfterTheLast) {
  robot::Joints target = start_.q_rad;
  target[3] += 0.001;
  const CycleResult first = send(joint_setpoint(target));
  EXPECT_TRUE(first.accepted);
  EXPECT_EQ(first.mode, Mode::kJointPosition);
  EXPECT_GT(first.command.q_rad[3], start_.q_rad[3]);
  // Cycles 1 and 2 without a setpoint still follow it; the third holds.
  EXPECT_FALSE(cycle(nullptr).flags & kFlagHolding);
  EXPECT_FALSE(cycle(nullptr).flags & kFlagHolding);
  const CycleResult held = cycle(nullptr);
  EXPECT_TRUE(held.flags & kFlagHolding);
  EXPECT_EQ(held.command.v_rad_s, robot::Joints::Zero());
  EXPECT_EQ(cycle(nullptr).command.q_rad, held.command.q_rad);
  EXPECT_EQ(controller_.following_seq(), 1u);
}

TEST_F(ArmControllerTest, KilledMidMotionTheArmStopsAtOnce) {
  robot::Joints q = start_.q_rad;
  CycleResult r;
  for (int k = 0; k < 100; ++k) {  // 0.3 rad/s on joint 1
    q[0] += 0.0006;
    r = send(joint_setpoint(q));
    ASSERT_TRUE(r.accepted) << why_;
  }
  ASSERT_GT(r.command.v_rad_s[0], 0.2);
  cycle(nullptr);
  cycle(nullptr);
  const CycleResult held = cycle(nullptr);
  EXPECT_TRUE(held.flags & kFlagHolding);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(cycle(nullptr).command.q_rad, held.command.q_rad);
}

struct BadCase {
  const char* name;
  Rejection expected;
};

TEST_F(ArmControllerTest, BadSetpointsMoveNothingAndAreCountedByReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<Setpoint, Rejection>> bad;
  robot::Joints q = start_.q_rad;
  q[2] += 0.01;
  {
    Setpoint s = joint_setpoint(q);
    s.stamp_ns = -5 * kPeriod / 2;  // 2.5 cycles old when taken (stamps here are relative)
    bad.emplace_back(s, Rejection::kStale);
  }
  {
    Setpoint s = joint_setpoint(q);
    s.stamp_ns = 10 * kPeriod;
    bad.emplace_back(s, Rejection::kFromTheFuture);
  }
  {
    Setpoint s = joint_setpoint(q);
    s.stamp_ns = -kPeriod / 2;
    s.valid_until_ns = -kPeriod / 4;
    bad.emplace_back(s, Rejection::kExpired);
  }
  {
    robot::Joints n = q;
    n[4] = nan;
    bad.emplace_back(joint_setpoint(n), Rejection::kNonFinite);
  }
  {
    robot::Joints far = q;
    far[1] = 2.0;  // S2's range is +-91 degrees
    bad.emplace_back(joint_setpoint(far), Rejection::kOutOfLimits);
  }
  {
    Setpoint s = joint_setpoint(q);
    s.mode = Mode::kUnknown;
    bad.emplace_back(s, Rejection::kUnknownMode);
  }
  {
    Setpoint s = joint_setpoint(q);
    s.mode = Mode::kCartesianPose;
    s.base_p_tcp_m = Eigen::Vector3d(1.5, 0.3, 0.4);
    bad.emplace_back(s, Rejection::kOutOfWorkspace);
  }
  {
    Setpoint s = joint_setpoint(q);
    s.mode = Mode::kCartesianPose;
    s.base_p_tcp_m = Eigen::Vector3d(0.5, 0, 0.3);
    s.base_q_tcp_wxyz = Eigen::Vector4d(0.5, 0.5, 0.5, 0.6);
    bad.emplace_back(s, Rejection::kNonFinite);
  }
  for (auto& [s, expected] : bad) {
    const bool keeps_stamp =
        expected == Rejection::kStale || expected == Rejection::kFromTheFuture || expected == Rejection::kExpired;
    if (keeps_stamp) {  // relative to the time of the cycle that takes it
      s.stamp_ns += now_ + kPeriod;
      if (s.valid_until_ns != 0) s.valid_until_ns += now_ + kPeriod;
    }
    const CycleResult r = keeps_stamp ? cycle(&s) : send(s);
    EXPECT_EQ(r.rejection, expected) << to_string(r.rejection) << ": " << why_;
    EXPECT_FALSE(r.accepted);
    EXPECT_TRUE(r.flags & kFlagRejected);
    EXPECT_EQ(r.command.q_rad, start_.q_rad) << why_;
    EXPECT_FALSE(why_.empty());
  }
  EXPECT_EQ(controller_.guard().rejected(), bad.size());
  EXPECT_EQ(controller_.guard().rejected(Rejection::kNonFinite), 2u);
  EXPECT_EQ(controller_.guard().summary(),
            "2 non-finite, 1 stale, 1 from the future, 1 expired, 1 unknown mode, 1 out of limits, 1 out of workspace");
}

TEST_F(ArmControllerTest, AReplayedSetpointIsRefused) {
  robot::Joints q = start_.q_rad;
  q[0] += 0.001;
  Setpoint s = joint_setpoint(q);
  s.stamp_ns = now_ + kPeriod - 1000;
  ASSERT_TRUE(cycle(&s).accepted);
  const CycleResult again = cycle(&s);
  EXPECT_EQ(again.rejection, Rejection::kNotNewer);
}

TEST_F(ArmControllerTest, ACartesianSetpointIsReachedThroughInverseKinematics) {
  const robot::ArmModel& m = controller_.model();
  Eigen::Isometry3d target = robot::forward(m, start_.q_rad);
  target.translation() += Eigen::Vector3d(0.0005, -0.0004, 0.0003);
  Setpoint s;
  s.mode = Mode::kCartesianPose;
  s.base_p_tcp_m = target.translation();
  const Eigen::Quaterniond o(target.linear());
  s.base_q_tcp_wxyz = Eigen::Vector4d(o.w(), o.x(), o.y(), o.z());
  CycleResult r;
  for (int k = 0; k < 100; ++k) {  // from rest, within the acceleration limits
    s.seq = ++seq_;
    r = send(s);
    ASSERT_TRUE(r.accepted) << why_;
  }
  EXPECT_LT(robot::pose_error(robot::forward(m, r.command.q_rad), target).norm(), 1e-6);
}

TEST(ArmDriver, OnlyTheSimulatedDriverIsBuilt) {
  EXPECT_NO_THROW(make_arm_driver("simulated", {}));
  EXPECT_THROW(make_arm_driver("pa10-arcnet", {}), std::invalid_argument);
}

}  // namespace
}  // namespace mitori::arm
