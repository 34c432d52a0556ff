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
    if (p.z() < 0 && p.x() > edge_x) m.contact_wrench.force_n.z() = -kStiffness * p.z();
    return m;
  }
};

skill::SkillCommand command(contact::SubSkill kind, const V& direction) {
  skill::SkillCommand c;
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

template <class World>
RunResult run(SkillRunner& r, const World& floor, Eigen::Isometry3d tcp, int max_cycles = 10000) {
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
  c.ends = {skill::CounterForce{4.0}};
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
  c.axes.force_controlled.translation[2] = true;
  c.axes.desired.force_n.z() = 5.0;
  c.ends = {skill::NormalDrag{2.0}};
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
    if (std::abs(tcp.translation().x() + 0.01) < 1e-5) pressed_mid_slide = m.contact_wrench.force_n.z();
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
  c.ends = {skill::CounterForce{4.0}};
  c.timeout_s = 0.5;
  SkillRunner r(c, {});
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = V(0, 0, 0.01);
  EXPECT_EQ(run(r, Floor{}, start).outcome, Outcome::kFailed);
  EXPECT_THAT(r.reason(), HasSubstr("timeout after 0.5 s"));
}

TEST(SkillRunner, AForceAboveTheLimitFails) {
  auto c = command(contact::SubSkill::kMakeContactTranslation, V(0, 0, -1));
  c.ends = {skill::CounterForce{90.0}};  // never reached before the 60 N limit
  RunnerOptions pushing;
  pushing.press_limit_n = 200.0;  // a make-contact otherwise stops advancing at 10 N
  SkillRunner r(c, pushing);
  EXPECT_EQ(run(r, Floor{}, Eigen::Isometry3d::Identity()).outcome, Outcome::kFailed);
  EXPECT_THAT(r.reason(), HasSubstr("above the 60.0 N limit"));
  EXPECT_GT(r.peak_force_n(), 60.0);
}

// Pressing into a hole it is beside, the make-contact presses no harder than its limit, and the
// torque of the rim it rests on moves it off the rim: the tool at y > 3 mm still rests on the rim,
// which pushes up 12 mm to the +y side of the tool's point; past it, it goes down to the bottom.
struct RimBesideAHole {
  Measurement at(const Eigen::Isometry3d& tcp) const {
    Measurement m;
    m.task_T_tcp = tcp;
    const V p = tcp.translation();
    double up = 0;
    if (p.y() > 0.003 && p.z() < 0) up = -kStiffness * p.z();  // on the rim
    if (p.z() < -0.040) up = -kStiffness * (p.z() + 0.040);    // at the bottom
    m.contact_wrench.force_n.z() = up;
    if (p.y() > 0.003) m.contact_wrench.torque_nm = V(0, 0.012, 0).cross(V(0, 0, up));
    return m;
  }
};

skill::SkillCommand insertion() {
  auto c = command(contact::SubSkill::kMakeContactTranslation, V(0, 0, -1));
  c.ends = {skill::CounterForce{4.0}};
  c.failures = {skill::EarlyContact{25.0}};
  c.expected_distance_m = 0.040;
  c.timeout_s = 20;
  c.axes.force_controlled.translation[0] = c.axes.force_controlled.translation[1] = true;  // the walls: zero force
  return c;
}

TEST(SkillRunner, PressedEarlyAMakeContactPushesNoHarderThanItsLimit) {
  RunnerOptions o;
  o.centring_gain_m_per_nm = 0;  // it stays on the rim
  SkillRunner r(insertion(), o);
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  tcp.translation() = V(0, 0.006, 0.001);
  const RimBesideAHole rim;
  r.start(rim.at(tcp));
  double most = 0;
  for (int k = 0; k < 2000; ++k) {
    const Measurement m = rim.at(tcp);
    most = std::max(most, m.contact_wrench.force_n.z());
    const CycleOutput out = r.cycle(m);
    ASSERT_EQ(out.outcome, Outcome::kRunning) << r.reason();
    tcp = out.task_T_tcp_setpoint;
  }
  EXPECT_LT(most, o.press_limit_n + 0.5);
  EXPECT_GT(most, o.press_limit_n - 1.0);
}

TEST(SkillRunner, TheRimsTorqueMovesThePegOffTheRimAndIntoTheHole) {
  SkillRunner r(insertion(), {});
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  tcp.translation() = V(0, 0.006, 0.001);
  const RunResult result = run(r, RimBesideAHole{}, tcp);
  ASSERT_EQ(result.outcome, Outcome::kSucceeded) << r.reason();
  EXPECT_LT(result.last.translation().y(), 0.003);
  EXPECT_LT(result.last.translation().z(), -0.039);  // at the bottom
}

// A top face at z = 0 with a hole whose mouth the peg fits only within 0.3 mm of its centre:
// off it, the peg rests on the rim's strip on the side it is off to, 12 mm from its centre.
struct MouthInAFace {
  V hole = V::Zero();
  Measurement at(const Eigen::Isometry3d& tcp) const {
    Measurement m;
    m.task_T_tcp = tcp;
    const V off = tcp.translation() - hole;
    const bool over_the_mouth = std::abs(off.x()) < 0.0003 && std::abs(off.y()) < 0.0003;
    double up = 0;
    if (!over_the_mouth && off.z() < 0) up = -kStiffness * off.z();
    if (off.z() < -0.040) up = -kStiffness * (off.z() + 0.040);  // at the bottom
    m.contact_wrench.force_n.z() = up;
    if (!over_the_mouth) {
      V lever = V::Zero();
      for (int k = 0; k < 2; ++k)
        if (std::abs(off[k]) >= 0.0003) lever[k] = off[k] > 0 ? 0.012 : -0.012;
      m.contact_wrench.torque_nm = lever.cross(V(0, 0, up));
    }
    return m;
  }
};

// Singular maintaining to constraining (the blind way): slid on the face to where the hole was
// believed, 1.5 mm and 1 mm short of it, the peg follows the strip's torque to the mouth and
// the command ends when the press has followed it in.
// Pressed down on the face with 5 N, to the hole believed at the origin.
skill::SkillCommand drop(double timeout_s) {
  auto c = command(contact::SubSkill::kSingularMaintainingToConstraining, V(0, 0, -1));
  c.axes.force_controlled.translation[2] = true;
  c.axes.desired.force_n.z() = 5.0;
  c.target_position_m = V(0, 0, 0);
  c.ends = {skill::PressGaveWay{0.003}};
  c.timeout_s = timeout_s;
  return c;
}

TEST(SkillRunner, ADropAtTheTargetFindsTheMouthByTheRimsTorque) {
  SkillRunner r(drop(10), {});
  MouthInAFace face;
  face.hole = V(-0.0015, 0.001, 0);
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  tcp.translation() = V(0.02, 0, -0.0015);
  const RunResult result = run(r, face, tcp);
  ASSERT_EQ(result.outcome, Outcome::kSucceeded) << r.reason();
  EXPECT_THAT(r.reason(), HasSubstr("gave way"));
  const V off = result.last.translation() - face.hole;
  EXPECT_LT(std::abs(off.x()), 0.0003);
  EXPECT_LT(std::abs(off.y()), 0.0003);
  EXPECT_LT(off.z(), -0.003);
}

// Without a mouth within reach the search goes on until the timeout ends it.
TEST(SkillRunner, ADropWithoutAMouthFailsByItsTimeout) {
  SkillRunner r(drop(2), {});
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  tcp.translation() = V(0.01, 0, -0.0015);
  EXPECT_EQ(run(r, Floor{}, tcp).outcome, Outcome::kFailed);
  EXPECT_THAT(r.reason(), HasSubstr("timeout"));
}

// A peg on its edge: the hinge along y through `hinge`, the edge pressed with 5 N; turned past
// flat (about +y), its face meets the top face, which pushes back 3 N m per radian about the hinge.
struct EdgeOnAFace {
  V hinge = V(0.015, 0, 0);
  Measurement at(const Eigen::Isometry3d& tcp) const {
    Measurement m;
    m.task_T_tcp = tcp;
    const double turned = std::atan2(tcp.linear()(0, 2), tcp.linear()(2, 2));
    m.contact_wrench.force_n = V(0, 0, 5.0);
    const V about_hinge(0, turned > 0 ? -3.0 * turned : 0.0, 0);
    m.contact_wrench.torque_nm = about_hinge - (tcp.translation() - hinge).cross(m.contact_wrench.force_n);
    return m;
  }
};

// Make-contact in rotation (the tilted way): turned about the hinge until the face pushes back.
TEST(SkillRunner, AMakeContactInRotationTurnsAboutItsAxisUntilTheFacePushesBack) {
  auto c = command(contact::SubSkill::kMakeContactRotation, V::Zero());
  c.rotation_axis = V::UnitY();
  c.axis_point_m = V(0.015, 0, 0);
  c.speed_m_s = 0.1;  // rad/s
  c.expected_distance_m = 0.15;
  c.axes.force_controlled.translation[2] = true;
  c.axes.desired.force_n.z() = 5.0;
  c.ends = {skill::CounterTorque{0.02}};
  SkillRunner r(c, {});
  const EdgeOnAFace edge;
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  tcp.linear() = Eigen::AngleAxisd(-0.15, V::UnitY()).toRotationMatrix();
  tcp.translation() = edge.hinge + tcp.linear() * V(-0.015, 0, 0);  // the peg's centre, its edge on the hinge
  const RunResult result = run(r, edge, tcp);
  ASSERT_EQ(result.outcome, Outcome::kSucceeded) << r.reason();
  EXPECT_THAT(r.reason(), HasSubstr("counter-torque"));
  const double turned = std::atan2(result.last.linear()(0, 2), result.last.linear()(2, 2));
  EXPECT_GT(turned, 0.0);
  EXPECT_LT(turned, 0.015);
  // Turned about the hinge, not about the peg's centre: the edge stayed where it was.
  EXPECT_LT((result.last * V(0.015, 0, 0) - edge.hinge).norm(), 1e-6);
}

}  // namespace
}  // namespace mitori::executor
