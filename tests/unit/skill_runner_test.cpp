// The hybrid loop of eq. 5.2 against a spring floor (the fingers' compliance and the contact as
// one 3000 N/m spring): a make-contact ends at its counter-force, a slide holds the pressing
// force and ends when the floor runs out under it (the drag drops), a timeout and an excessive
// force fail with their reasons.
#include <gtest/gtest.h>

#include <gmock/gmock.h>

#include "mitori/executor/skill_runner.hpp"

namespace mitori::executor {
namespace {

using ::testing::HasSubstr;
using V = Eigen::Vector3d;

constexpr double kStiffness = 3000;  // N/m

// A floor at z = 0 for x > edge_x: it pushes the tool up by the spring's compression.
struct Floor {
  double edge_x = -1.0;
  Measurement at(const Eigen::Isometry3d& tcp) const {
    Measurement m;
    m.task_T_tcp = tcp;
    const V p = tcp.translation();
    if (p.z() < 0 && p.x() > edge_x) m.contact_wrench[5] = -kStiffness * p.z();
    return m;
  }
};

planner::SkillCommand command(contact::SubSkill kind, const V& direction) {
  planner::SkillCommand c;
  c.kind = kind;
  c.direction = direction;
  c.speed_m_s = 0.01;
  c.timeout_s = 5;
  return c;
}

struct RunResult {
  Outcome outcome = Outcome::kRunning;
  Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
  int cycles = 0;
};

RunResult run(SkillRunner& r, const Floor& floor, Eigen::Isometry3d tcp, int max_cycles = 10000) {
  r.start(floor.at(tcp));
  RunResult out;
  for (; out.cycles < max_cycles && out.outcome == Outcome::kRunning; ++out.cycles) {
    const CycleOutput o = r.cycle(floor.at(tcp));
    out.outcome = o.outcome;
    tcp = o.task_T_tcp_setpoint;  // an ideal arm
  }
  out.last = tcp;
  return out;
}

TEST(SkillRunner, AMakeContactEndsAtItsCounterForce) {
  auto c = command(contact::SubSkill::kMakeContactTranslation, V(0, 0, -1));
  c.end_force_n = 4.0;
  SkillRunner r(c, {});
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = V(0, 0, 0.005);
  const RunResult result = run(r, Floor{}, start);
  ASSERT_EQ(result.outcome, Outcome::kSucceeded) << r.reason();
  EXPECT_NEAR(-result.last.translation().z() * kStiffness, 4.0, 0.5);
  EXPECT_THAT(r.reason(), HasSubstr("counter-force"));
}

TEST(SkillRunner, ASlidePressesWithItsForceAndEndsWhenTheDragDrops) {
  auto c = command(contact::SubSkill::kSlideTranslation, V(-1, 0, 0));
  c.axes.force_controlled[5] = true;
  c.axes.desired_wrench[5] = 5.0;
  c.end_drag_n = 2.0;
  SkillRunner r(c, {});
  Floor floor;
  floor.edge_x = -0.02;
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  tcp.translation() = V(0, 0, 0.0005);
  r.start(floor.at(tcp));
  double pressed_mid_slide = 0;
  Outcome outcome = Outcome::kRunning;
  int k = 0;
  for (; k < 10000 && outcome == Outcome::kRunning; ++k) {
    const Measurement m = floor.at(tcp);
    if (std::abs(tcp.translation().x() + 0.01) < 1e-5) pressed_mid_slide = m.contact_wrench[5];
    const CycleOutput o = r.cycle(m);
    outcome = o.outcome;
    tcp = o.task_T_tcp_setpoint;
  }
  ASSERT_EQ(outcome, Outcome::kSucceeded) << r.reason();
  EXPECT_NEAR(pressed_mid_slide, 5.0, 0.1);
  EXPECT_NEAR(tcp.translation().x(), -0.02, 0.001);  // just past the edge
  EXPECT_THAT(r.reason(), HasSubstr("normal drag"));
}

TEST(SkillRunner, NoContactWithinTheTimeoutFails) {
  auto c = command(contact::SubSkill::kMakeContactTranslation, V(1, 0, 0));
  c.end_force_n = 4.0;
  c.timeout_s = 0.5;
  SkillRunner r(c, {});
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = V(0, 0, 0.01);
  EXPECT_EQ(run(r, Floor{}, start).outcome, Outcome::kFailed);
  EXPECT_THAT(r.reason(), HasSubstr("timeout after 0.5 s"));
}

TEST(SkillRunner, AForceAboveTheLimitFails) {
  auto c = command(contact::SubSkill::kMakeContactTranslation, V(0, 0, -1));
  c.end_force_n = 90.0;  // never reached before the 60 N limit
  RunnerOptions pushing;
  pushing.press_limit_n = 200.0;  // a make-contact otherwise stops advancing at 10 N
  SkillRunner r(c, pushing);
  EXPECT_EQ(run(r, Floor{}, Eigen::Isometry3d::Identity()).outcome, Outcome::kFailed);
  EXPECT_THAT(r.reason(), HasSubstr("above the 60.0 N limit"));
  EXPECT_GT(r.peak_force_n(), 60.0);
}

}  // namespace
}  // namespace mitori::executor
