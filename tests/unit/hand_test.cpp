// The hand: fingertip frames, one wrench shared among the fingertips and summed back exactly,
// grasp stopping each finger where it touches, release, hold after 3 cycles without a valid
// setpoint (never opening), and bad setpoints refused and counted.
#include <gtest/gtest.h>

#include <limits>

#include "mitori/hand/hand_controller.hpp"
#include "mitori/robot/hand_model.hpp"

namespace mitori::hand {
namespace {

using robot::Rejection;
constexpr int64_t kPeriod = 2'000'000;

TEST(HandModel, TheRightHandHasFourFingersTheLeftThree) {
  EXPECT_EQ(robot::HandModel::right().fingers.size(), 4u);
  EXPECT_EQ(robot::HandModel::left().fingers.size(), 3u);
  // Straight fingers point along the hand's z, 35 mm past the grasp centre.
  const Eigen::Isometry3d tip = robot::HandModel::right().hand_T_fingertip(0, {0, 0, 0});
  EXPECT_NEAR((tip.translation() - Eigen::Vector3d(0.045, 0.012, 0.035)).norm(), 0, 1e-12);
}

TEST(HandModel, ClosingFingersMoveTowardTheCentre) {
  const robot::HandModel h = robot::HandModel::right();
  for (size_t i = 0; i < h.fingers.size(); ++i) {
    const double open_x = std::abs(h.hand_T_fingertip(i, h.open_rad).translation().x());
    const double closed_x = std::abs(h.hand_T_fingertip(i, h.closed_rad).translation().x());
    EXPECT_LT(closed_x, open_x) << "finger " << i;
  }
}

TEST(HandModel, AWrenchSharedAmongTheFingertipsSumsBackExactly) {
  for (const auto& h : {robot::HandModel::right(), robot::HandModel::left()}) {
    std::vector<robot::FingerJoints> q(h.fingers.size(), robot::FingerJoints{0.7, 0.5, 0.3});
    const auto w = spatial::Wrench::of({3.0, -1.5, 12.0}, {0.2, -0.05, 0.01});
    const auto shares = share_among_fingertips(h, q, w);
    const spatial::Wrench error = sum_fingertips(h, q, shares) - w;
    EXPECT_LT(error.force_n.norm() + error.torque_nm.norm(), 1e-12) << h.name;
  }
}

class HandControllerTest : public ::testing::Test {
 protected:
  HandControllerTest() : controller_(robot::HandModel::right(), robot::SetpointTiming{}) { controller_.start({}); }

  CycleResult send(Setpoint s, std::array<bool, kMaxFingers> touching = {}) {
    now_ += kPeriod;
    s.seq = ++seq_;
    s.stamp_ns = now_ - 100'000;
    why_.clear();
    return controller_.cycle(&s, now_, touching, why_);
  }
  CycleResult idle(std::array<bool, kMaxFingers> touching = {}) {
    now_ += kPeriod;
    return controller_.cycle(nullptr, now_, touching, why_);
  }
  static Setpoint grasp(double force_n) {
    Setpoint s;
    s.mode = Mode::kGrasp;
    s.grasp_force_n = force_n;
    return s;
  }

  HandController controller_;
  int64_t now_ = 1'000'000'000'000;
  uint64_t seq_ = 0;
  std::string why_;
};

TEST_F(HandControllerTest, AGraspStopsEachFingerWhereItTouches) {
  std::array<bool, kMaxFingers> touching{};
  CycleResult r;
  for (int k = 0; k < 200; ++k) {
    if (k == 50) touching[0] = true;  // finger 1 meets the part first
    if (k == 80) touching = {true, true, true, true, false};
    r = send(grasp(10.0), touching);
    ASSERT_TRUE(r.accepted) << why_;
  }
  EXPECT_EQ(r.mode, Mode::kGrasp);
  EXPECT_EQ(r.grasp_force_n, 10.0);
  EXPECT_LT(r.command[0][0], r.command[1][0]);  // stopped sooner
  EXPECT_LT(r.command[1][0], robot::HandModel::right().closed_rad[0]);
}

TEST_F(HandControllerTest, WithoutSetpointsItHoldsAndKeepsSqueezing) {
  CycleResult r;
  const std::array<bool, kMaxFingers> touching{true, true, true, true, false};
  for (int k = 0; k < 60; ++k) r = send(grasp(10.0), k < 30 ? std::array<bool, kMaxFingers>{} : touching);
  idle(touching);
  idle(touching);
  const CycleResult held = idle();  // not touching any more: a hold still does not move
  EXPECT_TRUE(held.flags & kFlagHolding);
  EXPECT_EQ(held.mode, Mode::kHold);
  EXPECT_EQ(held.grasp_force_n, 10.0);
  EXPECT_EQ(held.command, r.command);
  EXPECT_GT(held.command[0][0], 0.0);
}

TEST_F(HandControllerTest, ReleaseOpensTheFingers) {
  for (int k = 0; k < 200; ++k) send(grasp(10.0));
  Setpoint release;
  release.mode = Mode::kRelease;
  CycleResult r;
  for (int k = 0; k < 400; ++k) r = send(release);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(r.command[i], robot::HandModel::right().open_rad);
}

TEST_F(HandControllerTest, BadSetpointsAreRefusedByReason) {
  Setpoint pos;
  pos.mode = Mode::kPosition;
  pos.finger_count = 4;
  Setpoint nan_joint = pos;
  nan_joint.q_rad[2][1] = std::numeric_limits<double>::quiet_NaN();
  Setpoint too_far = pos;
  too_far.q_rad[3][0] = 2.5;
  Setpoint wrong_count = pos;
  wrong_count.finger_count = 3;
  Setpoint unknown;
  unknown.mode = Mode::kUnknown;
  const std::pair<Setpoint, Rejection> cases[] = {
      {nan_joint, Rejection::kNonFinite},
      {too_far, Rejection::kOutOfLimits},
      {wrong_count, Rejection::kOutOfLimits},
      {grasp(400.0), Rejection::kOutOfLimits},
      {grasp(std::numeric_limits<double>::infinity()), Rejection::kNonFinite},
      {unknown, Rejection::kUnknownMode}};
  for (const auto& [s, expected] : cases) {
    const CycleResult r = send(s);
    EXPECT_EQ(r.rejection, expected) << why_;
    EXPECT_FALSE(why_.empty());
    EXPECT_EQ(r.command, FingerArray{});
  }
  EXPECT_EQ(controller_.guard().rejected(), 6u);
}

}  // namespace
}  // namespace mitori::hand
