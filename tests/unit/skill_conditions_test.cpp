// The sub-skill model: each end and failure condition holds on its own measurement and is
// confirmed with its own count, and each kind's definition gives a command its conditions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/skill/conditions.hpp"
#include "mitori/skill/kinds.hpp"

namespace mitori::skill {
namespace {

using ::testing::HasSubstr;

constexpr int kConfirm = 3;

// Steps `monitor` `cycles` times on `r`; the verdict of the last.
Verdict run(ConditionMonitor& monitor, const Reading& r, int cycles, std::string& reason) {
  Verdict v = Verdict::kRunning;
  for (int i = 0; i < cycles && v == Verdict::kRunning; ++i) v = monitor.check(r, reason);
  return v;
}

Reading pushed_back(double counter_force_n, bool early) {
  Reading r;
  r.counter_force_n = counter_force_n;
  r.force_n = counter_force_n;
  r.early = early;
  return r;
}

TEST(ConditionMonitor, ACounterForceMustHoldForItsConfirmationCycles) {
  ConditionMonitor m({CounterForce{4.0}}, {}, kConfirm);
  std::string why;
  EXPECT_EQ(m.check(pushed_back(0.0, false), why), Verdict::kRunning);  // free
  EXPECT_EQ(run(m, pushed_back(5.0, false), kConfirm - 1, why), Verdict::kRunning);
  EXPECT_EQ(m.check(pushed_back(5.0, false), why), Verdict::kSucceeded);
  EXPECT_THAT(why, HasSubstr("counter-force 5.0 N"));
}

TEST(ConditionMonitor, ACounterForceItStartedInDoesNotEndIt) {
  ConditionMonitor m({CounterForce{4.0}}, {}, kConfirm);
  std::string why;
  // Still pressed by the sub-skill before: not a contact it made.
  EXPECT_EQ(run(m, pushed_back(5.0, false), 10, why), Verdict::kRunning);
  EXPECT_EQ(run(m, pushed_back(1.0, false), 1, why), Verdict::kRunning);  // let go
  EXPECT_EQ(run(m, pushed_back(5.0, false), kConfirm, why), Verdict::kSucceeded);
}

// One shared counter let cycles counted under the early-contact test carry into the
// counter-force end: a make-contact that had been pushed back early ended on the first cycle
// past half its travel.
TEST(ConditionMonitor, CyclesCountedEarlyDoNotCarryIntoTheEnd) {
  ConditionMonitor m({CounterForce{4.0}}, {EarlyContact{25.0}}, kConfirm);
  std::string why;
  EXPECT_EQ(run(m, pushed_back(1.0, true), 1, why), Verdict::kRunning);
  EXPECT_EQ(run(m, pushed_back(5.0, true), kConfirm + 2, why), Verdict::kRunning);  // early, below 25 N
  EXPECT_EQ(m.check(pushed_back(5.0, false), why), Verdict::kRunning) << "the end counts from its first cycle";
  EXPECT_EQ(run(m, pushed_back(5.0, false), kConfirm - 1, why), Verdict::kSucceeded);
}

TEST(ConditionMonitor, AnEarlyContactFailsWithTheDemonstratedTravel) {
  ConditionMonitor m({CounterForce{4.0}}, {EarlyContact{25.0}}, kConfirm);
  Reading r = pushed_back(30.0, true);
  r.travelled_m = 0.004;
  r.expected_distance_m = 0.040;
  std::string why;
  EXPECT_EQ(run(m, r, kConfirm, why), Verdict::kFailed);
  EXPECT_THAT(why, HasSubstr("after 4.0 mm of a demonstrated 40.0 mm"));
}

TEST(ConditionMonitor, TheDragEndsASlideOnlyOnceThePressIsMade) {
  ConditionMonitor m({NormalDrag{2.0}}, {AgainstMotion{15.0}}, kConfirm);
  Reading r;
  r.pressed_n = 0.5;
  r.wanted_n = 5.0;
  std::string why;
  EXPECT_EQ(run(m, r, 10, why), Verdict::kRunning);
  r.pressed_established = true;
  EXPECT_EQ(run(m, r, kConfirm, why), Verdict::kSucceeded);
  EXPECT_THAT(why, HasSubstr("normal drag 0.5 N"));
}

TEST(ConditionMonitor, ImmediateEndsNeedNoConfirmation) {
  Reading r;
  r.travelled_m = 0.006;
  std::string why;
  ConditionMonitor travelled({Travelled{0.006}}, {}, kConfirm);
  EXPECT_EQ(travelled.check(r, why), Verdict::kSucceeded);
  ConditionMonitor at({AtTarget{}}, {}, kConfirm);
  EXPECT_EQ(at.check(r, why), Verdict::kRunning);
  r.at_target = true;
  EXPECT_EQ(at.check(r, why), Verdict::kSucceeded);
  ConditionMonitor gave_way({PressGaveWay{0.003}}, {}, kConfirm);
  r.pressed_established = true;
  r.pressed_in_m = 0.004;
  EXPECT_EQ(gave_way.check(r, why), Verdict::kSucceeded);
  EXPECT_THAT(why, HasSubstr("gave way 4.0 mm"));
}

TEST(ConditionMonitor, AnEndThatHoldsWinsOverAFailureInTheSameCycle) {
  ConditionMonitor m({ContactLeft{0.5}}, {PressLost{0.2}}, 1);
  Reading r;
  r.force_n = 0.1;
  r.pressed_established = true;
  r.wanted_n = 5;
  r.pressed_n = 0.1;
  std::string why;
  EXPECT_EQ(m.check(r, why), Verdict::kSucceeded);
  EXPECT_THAT(why, HasSubstr("contact left"));
  ConditionMonitor lost({}, {PressLost{0.2}}, 1);
  EXPECT_EQ(lost.check(r, why), Verdict::kFailed);
  EXPECT_THAT(why, HasSubstr("pressed contact lost"));
}

TEST(ConditionProblems, AValueNoRobotCanUseIsNamed) {
  EXPECT_EQ(problem(EndCondition{CounterForce{4}}), "");
  EXPECT_THAT(problem(EndCondition{CounterForce{-4}}), HasSubstr("counter-force"));
  EXPECT_THAT(problem(EndCondition{Travelled{NAN}}), HasSubstr("as demonstrated"));
  EXPECT_THAT(problem(FailCondition{PressLost{1.5}}), HasSubstr("press below"));
}

SkillCommand pressing(contact::SubSkill kind) {
  SkillCommand c;
  c.kind = kind;
  c.axes.force_controlled.translation[2] = true;
  c.axes.desired.force_n.z() = 5.0;
  c.expected_distance_m = 0.01;
  return c;
}

TEST(SubSkillKinds, EachKindGivesItsCommandItsConditions) {
  const Thresholds t;
  SkillCommand make = pressing(contact::SubSkill::kMakeContactTranslation);
  definition(make.kind).conditions(t, make);
  EXPECT_EQ(make.ends, std::vector<EndCondition>{CounterForce{t.end_force_n}});
  EXPECT_EQ(make.failures,
            (std::vector<FailCondition>{EarlyContact{t.early_contact_n}, PressLost{t.press_lost_fraction}}));
  EXPECT_TRUE(make.presses_into_contact());

  SkillCommand slide = pressing(contact::SubSkill::kSlideTranslation);
  slide.target_position_m = Eigen::Vector3d(0, 0, 0.06);
  definition(slide.kind).conditions(t, slide);
  EXPECT_EQ(slide.ends, std::vector<EndCondition>{AtTarget{}});
  EXPECT_EQ(slide.failures, std::vector<FailCondition>{AgainstMotion{t.against_motion_n}});
  EXPECT_FALSE(slide.presses_into_contact());

  SkillCommand turn = pressing(contact::SubSkill::kMakeContactRotation);
  definition(turn.kind).conditions(t, turn);
  EXPECT_EQ(turn.ends, std::vector<EndCondition>{CounterTorque{t.end_torque_nm}});
  EXPECT_EQ(turn.failures, std::vector<FailCondition>{PressLost{t.press_lost_fraction}});
  EXPECT_TRUE(turn.turns());

  SkillCommand detach = pressing(contact::SubSkill::kDetach);
  definition(detach.kind).conditions(t, detach);
  EXPECT_EQ(detach.ends, std::vector<EndCondition>{ContactLeft{t.contact_left_n}});

  SkillCommand move;  // free, unpressed, as far as demonstrated
  move.expected_distance_m = 0.02;
  definition(move.kind).conditions(t, move);
  EXPECT_EQ(move.ends, std::vector<EndCondition>{Travelled{0.02}});
  EXPECT_TRUE(move.failures.empty());
}

TEST(SubSkillKinds, EveryKindHasOneDefinition) {
  for (const auto& k : kinds()) EXPECT_EQ(definition(k.kind).kind, k.kind);
  EXPECT_EQ(definition(contact::SubSkill::kSlideRotation).motion, Motion::kRotation);
  EXPECT_FALSE(definition(contact::SubSkill::kSlideRotation).executed);
  EXPECT_TRUE(definition(contact::SubSkill::kMakeContactRotation).executed);
}

TEST(ConditionMonitor, ACounterTorqueEndsATurnPastHalfOfIt) {
  ConditionMonitor m({CounterTorque{0.02}}, {}, kConfirm);
  std::string why;
  Reading r;
  r.counter_torque_nm = 0.05;
  r.early = true;  // not yet half of the demonstrated turn
  for (int i = 0; i < 2 * kConfirm; ++i) EXPECT_EQ(m.check(r, why), Verdict::kRunning);
  r.early = false;
  r.counter_torque_nm = 0.0;  // let go of what it started in, then meets the face
  EXPECT_EQ(m.check(r, why), Verdict::kRunning);
  r.counter_torque_nm = 0.03;
  Verdict v = Verdict::kRunning;
  for (int i = 0; i < kConfirm && v == Verdict::kRunning; ++i) v = m.check(r, why);
  EXPECT_EQ(v, Verdict::kSucceeded);
  EXPECT_THAT(why, HasSubstr("counter-torque"));
}

}  // namespace
}  // namespace mitori::skill
