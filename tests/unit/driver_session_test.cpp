// The arm's and the hand's sessions without DDS, over mock drivers: the lifecycle in order
// (nothing written before activation), each cycle written then read with its period, a fault
// in any driver call holding the arm or the hand where it was last measured and naming the call
// and the reason (never an exception), recovery only when asked, and the driver deactivated on
// shutdown and on destruction.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "mitori/arm/arm_session.hpp"
#include "mitori/hand/hand_session.hpp"
#include "support/mock_drivers.hpp"

namespace mitori {
namespace {

using robot::DriverState;
using testing::DriverScript;
using ::testing::ElementsAre;
constexpr int64_t kPeriod = 2'000'000;

class ArmSessionTest : public ::testing::Test {
 protected:
  ArmSessionTest() { start_.q_rad = robot::ArmModel::pa10(0.15).preferred_rad; }

  std::unique_ptr<arm::ArmSession> make() {
    auto driver = std::make_unique<testing::MockArmDriver>(script_, start_);
    mock_ = driver.get();
    return std::make_unique<arm::ArmSession>(arm::ArmController(robot::ArmModel::pa10(0.15), robot::SetpointTiming{}),
                                             std::move(driver));
  }
  std::unique_ptr<arm::ArmSession> active() {
    auto s = make();
    s->configure();
    EXPECT_TRUE(s->activate(now_).ok());
    return s;
  }
  // A small joint move, stamped just before the cycle that takes it.
  arm::Setpoint toward(double joint1_offset_rad) {
    arm::Setpoint s;
    s.seq = ++seq_;
    s.stamp_ns = now_ + kPeriod - 100'000;
    s.mode = arm::Mode::kJointPosition;
    s.q_rad = start_.q_rad;
    s.q_rad[0] += joint1_offset_rad;
    return s;
  }
  const arm::ArmStep& cycle(arm::ArmSession& session, const arm::Setpoint* s) {
    now_ += kPeriod;
    return session.step(s, now_);
  }

  DriverScript script_;
  testing::MockArmDriver* mock_ = nullptr;
  robot::JointMotion start_;
  int64_t now_ = 1'000'000'000;
  uint64_t seq_ = 0;
};

TEST_F(ArmSessionTest, ActivationConfiguresActivatesAndStartsAtTheMeasuredJoints) {
  auto session = active();
  EXPECT_THAT(script_.calls, ElementsAre("configure", "activate", "read"));
  const arm::ArmStep& step = cycle(*session, nullptr);
  EXPECT_EQ(step.status.driver, DriverState::kActive);
  EXPECT_TRUE(step.measured.q_rad.isApprox(start_.q_rad));
  EXPECT_TRUE(step.status.fault.empty());
}

TEST_F(ArmSessionTest, NothingIsWrittenBeforeActivation) {
  auto session = make();
  const arm::Setpoint s = toward(0.01);
  cycle(*session, &s);
  EXPECT_TRUE(script_.calls.empty());
  session->configure();
  const arm::ArmStep& step = cycle(*session, &s);
  EXPECT_EQ(script_.count("write"), 0);
  EXPECT_EQ(step.status.driver, DriverState::kInactive);
  EXPECT_EQ(step.cycle.mode, arm::Mode::kHold);
  EXPECT_TRUE(step.cycle.flags & arm::kFlagHolding);
}

TEST_F(ArmSessionTest, EachCycleWritesTheCommandThenReadsItWithThePeriod) {
  auto session = active();
  const arm::Setpoint s = toward(0.001);
  const arm::ArmStep& step = cycle(*session, &s);
  ASSERT_TRUE(step.cycle.accepted) << session->why();
  EXPECT_THAT(script_.calls, ElementsAre("configure", "activate", "read", "write", "read"));
  EXPECT_EQ(mock_->last_period_ns, kPeriod);
  EXPECT_EQ(script_.writes_while_inactive, 0);
  EXPECT_TRUE(step.measured.q_rad.isApprox(step.cycle.command.q_rad));
  EXPECT_GT(step.measured.q_rad[0], start_.q_rad[0]);
  EXPECT_EQ(step.status.following_seq, s.seq);
}

TEST_F(ArmSessionTest, AReadFaultHoldsTheArmAtTheLastGoodJointsAndNamesTheReason) {
  auto session = active();
  for (int k = 0; k < 5; ++k) {
    const arm::Setpoint s = toward(0.001 * (k + 1));
    cycle(*session, &s);
  }
  const robot::Joints last_good = session->step(nullptr, now_ += kPeriod).measured.q_rad;
  script_.fail("read", "ARCNET: no answer from servo board 3");
  const arm::Setpoint s = toward(0.01);
  const arm::ArmStep& step = cycle(*session, &s);

  EXPECT_EQ(step.status.driver, DriverState::kFault);
  EXPECT_EQ(step.status.fault, "read: ARCNET: no answer from servo board 3");
  EXPECT_EQ(step.cycle.mode, arm::Mode::kHold);
  EXPECT_TRUE(step.cycle.flags & arm::kFlagHolding);
  EXPECT_TRUE(step.measured.q_rad.isApprox(last_good));  // not what the failed read left behind
  EXPECT_TRUE(step.measured.v_rad_s.isZero());
  EXPECT_EQ(script_.calls.back(), "deactivate");  // brakes on
  EXPECT_FALSE(script_.active);
  const int writes = script_.count("write");
  for (int k = 0; k < 5; ++k) {
    const arm::Setpoint more = toward(0.02);
    EXPECT_EQ(cycle(*session, &more).status.driver, DriverState::kFault);
  }
  EXPECT_EQ(script_.count("write"), writes);
  EXPECT_EQ(script_.writes_while_inactive, 0);
}

TEST_F(ArmSessionTest, AWriteFaultHoldsTheArmWithoutReadingAgain) {
  auto session = active();
  script_.fail("write", "servo board 5: overcurrent");
  const arm::Setpoint s = toward(0.001);
  const arm::ArmStep& step = cycle(*session, &s);
  EXPECT_EQ(step.status.fault, "write: servo board 5: overcurrent");
  EXPECT_TRUE(step.measured.q_rad.isApprox(start_.q_rad));
  EXPECT_THAT(script_.calls, ElementsAre("configure", "activate", "read", "write", "deactivate"));
}

TEST_F(ArmSessionTest, AnActivationFaultHoldsInsteadOfThrowing) {
  auto session = make();
  session->configure();
  script_.fail("activate", "brakes did not release");
  const robot::DriverStatus st = session->activate(now_);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(session->fault(), "activate: brakes did not release");
  const arm::Setpoint s = toward(0.001);
  EXPECT_EQ(cycle(*session, &s).status.driver, DriverState::kFault);
  EXPECT_EQ(script_.count("write"), 0);
}

TEST_F(ArmSessionTest, AConfigurationFaultIsAStartUpError) {
  auto session = make();
  script_.fail("configure", "/dev/arcnet0: no such device");
  EXPECT_THAT([&] { session->configure(); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("/dev/arcnet0: no such device")));
}

TEST_F(ArmSessionTest, RecoveryStartsAfreshAtTheMeasuredJointsAndWaitsForANewSetpoint) {
  auto session = active();
  for (int k = 0; k < 5; ++k) {
    const arm::Setpoint s = toward(0.001 * (k + 1));
    cycle(*session, &s);
  }
  script_.fail("write", "bus glitch");
  const arm::Setpoint s = toward(0.01);
  const robot::Joints held = cycle(*session, &s).measured.q_rad;
  script_.heal();

  ASSERT_TRUE(session->recover(now_).ok());
  const arm::ArmStep& idle = cycle(*session, nullptr);
  EXPECT_EQ(idle.status.driver, DriverState::kActive);
  EXPECT_TRUE(idle.status.fault.empty());
  EXPECT_TRUE(idle.measured.q_rad.isApprox(held));
  const arm::Setpoint again = toward(0.01);
  EXPECT_TRUE(cycle(*session, &again).cycle.accepted) << session->why();
}

TEST_F(ArmSessionTest, ShutdownAndDestructionDeactivateTheDriver) {
  {
    auto session = active();
    session->deactivate();
    EXPECT_EQ(script_.calls.back(), "deactivate");
    EXPECT_EQ(session->driver_state(), DriverState::kInactive);
  }
  EXPECT_EQ(script_.count("deactivate"), 1);  // not twice
  script_.calls.clear();
  { auto session = active(); }
  EXPECT_THAT(script_.calls, ElementsAre("configure", "activate", "read", "deactivate"));
}

TEST(ArmDriverRegistry, AnUnknownDriverNamesTheBuiltOnes) {
  EXPECT_THAT([] { arm::make_arm_driver("pa10-arcnet", {}); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("built: simulated")));
  EXPECT_TRUE(arm::ArmDriverRegistry::has("simulated"));
  EXPECT_TRUE(hand::HandDriverRegistry::has("simulated"));
}

class HandSessionTest : public ::testing::Test {
 protected:
  HandSessionTest() {
    for (size_t i = 0; i < model_.fingers.size(); ++i) open_[i] = model_.open_rad;
  }
  std::unique_ptr<hand::HandSession> make() {
    auto driver = std::make_unique<testing::MockHandDriver>(script_, open_);
    mock_ = driver.get();
    return std::make_unique<hand::HandSession>(hand::HandController(model_, robot::SetpointTiming{}),
                                               std::move(driver));
  }
  std::unique_ptr<hand::HandSession> active() {
    auto s = make();
    s->configure();
    EXPECT_TRUE(s->activate(now_).ok());
    return s;
  }
  hand::Setpoint grasp() {
    hand::Setpoint s;
    s.seq = ++seq_;
    s.stamp_ns = now_ + kPeriod - 100'000;
    s.mode = hand::Mode::kGrasp;
    s.grasp_force_n = kForceN;
    return s;
  }
  const hand::HandStep& cycle(hand::HandSession& session, const hand::Setpoint* s) {
    now_ += kPeriod;
    return session.step(s, now_);
  }

  static constexpr double kForceN = 5.0;
  robot::HandModel model_ = robot::HandModel::right();
  hand::FingerArray open_{};
  DriverScript script_;
  testing::MockHandDriver* mock_ = nullptr;
  int64_t now_ = 1'000'000'000;
  uint64_t seq_ = 0;
};

TEST_F(HandSessionTest, NothingIsWrittenBeforeActivation) {
  auto session = make();
  session->configure();
  const hand::Setpoint s = grasp();
  const hand::HandStep& step = cycle(*session, &s);
  EXPECT_EQ(script_.count("write"), 0);
  EXPECT_EQ(step.status.driver, DriverState::kInactive);
  EXPECT_EQ(step.cycle.mode, hand::Mode::kHold);
}

TEST_F(HandSessionTest, AGraspStopsTheFingerItsDriverFeelsTouching) {
  auto session = active();
  mock_->touch(0);
  hand::HandStep step;
  for (int k = 0; k < 20; ++k) {
    const hand::Setpoint s = grasp();
    step = cycle(*session, &s);
    ASSERT_TRUE(step.cycle.accepted) << session->why();
  }
  EXPECT_EQ(step.reading.q_rad[0], open_[0]);
  EXPECT_NE(step.reading.q_rad[1], open_[1]);
  EXPECT_EQ(mock_->last_force_n, kForceN);
  EXPECT_EQ(script_.writes_while_inactive, 0);
}

TEST_F(HandSessionTest, AReadFaultHoldsTheFingersKeepsTheGraspForceAndNamesTheReason) {
  auto session = active();
  for (int k = 0; k < 10; ++k) {
    const hand::Setpoint s = grasp();
    cycle(*session, &s);
  }
  const hand::FingerArray last_good = session->step(nullptr, now_ += kPeriod).reading.q_rad;
  script_.fail("read", "fingertip sensor 2: CRC error");
  const hand::Setpoint s = grasp();
  const hand::HandStep& step = cycle(*session, &s);

  EXPECT_EQ(step.status.driver, DriverState::kFault);
  EXPECT_EQ(step.status.fault, "read: fingertip sensor 2: CRC error");
  EXPECT_EQ(step.cycle.mode, hand::Mode::kHold);
  EXPECT_TRUE(step.cycle.flags & hand::kFlagHolding);
  EXPECT_EQ(step.cycle.grasp_force_n, kForceN);  // a held part stays in the hand
  EXPECT_EQ(step.reading.q_rad, last_good);
  EXPECT_EQ(script_.calls.back(), "deactivate");
  const int writes = script_.count("write");
  const hand::Setpoint more = grasp();
  cycle(*session, &more);
  EXPECT_EQ(script_.count("write"), writes);
}

TEST_F(HandSessionTest, DestructionDeactivatesTheDriver) {
  { auto session = active(); }
  EXPECT_THAT(script_.calls, ElementsAre("configure", "activate", "read", "deactivate"));
}

}  // namespace
}  // namespace mitori
