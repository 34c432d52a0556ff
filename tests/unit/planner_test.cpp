// The planner's core on the thesis's peg-in-hole, the states made from the shipped models: the
// position/force selection of 5.2 per state, and the plan's commands (directions, pressing
// forces, end conditions).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/planner/plan.hpp"
#include "mitori/planner/task_input.hpp"

namespace mitori::planner {
namespace {

using ::testing::HasSubstr;
using V = Eigen::Vector3d;
using K = skill::AxisKind;
using skill::AxisSelection;

struct Scene {
  contact::Polyhedron peg = contact::Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/peg.off");
  contact::Polyhedron block = contact::Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/block.off");

  // The peg upright with its bottom-face centre at `p` (block frame).
  contact::ContactRelation at(const V& p) const {
    Eigen::Isometry3d block_T_peg = Eigen::Isometry3d::Identity();
    block_T_peg.translation() = p;
    return contact::detect_contacts(peg, block_T_peg, block, Eigen::Isometry3d::Identity(), 1e-4);
  }
};

TaskTransition transition(size_t from, size_t to, contact::SubSkill kind, const V& direction) {
  TaskTransition t;
  t.from_state = from;
  t.to_state = to;
  t.kind = kind;
  t.direction = direction;
  return t;
}

const Scene& scene() {
  static const Scene s;
  return s;
}

TEST(SelectAxes, OnTheTopFaceItSlidesByPositionAndPressesDown) {
  const AxisSelection s = select_axes(scene().at(V(0.032, 0, 0.06)), 5.0);
  EXPECT_EQ(s.kinds.translation[0], K::kMaintaining);
  EXPECT_EQ(s.kinds.translation[1], K::kMaintaining);
  EXPECT_EQ(s.kinds.translation[2], K::kDetachingPlus);
  EXPECT_DOUBLE_EQ(s.desired.force_n.z(), 5.0);  // the face pushes the peg up: it is pressed down
  EXPECT_TRUE(s.force_controlled.rotation[0]);   // tilting lifts it off: zero torque, it sits flat
  EXPECT_TRUE(s.force_controlled.rotation[1]);
  EXPECT_DOUBLE_EQ(s.desired.torque_nm.x(), 0.0);
  EXPECT_FALSE(s.force_controlled.rotation[2]);  // turning on the face keeps the contact
}

TEST(SelectAxes, InTheHoleTheWallsGetZeroForceAndTheBottomIsPressed) {
  const AxisSelection in_hole = select_axes(scene().at(V(0, 0, 0.04)), 5.0);
  EXPECT_EQ(in_hole.kinds.translation[0], K::kConstraining);
  EXPECT_EQ(in_hole.kinds.translation[1], K::kConstraining);
  EXPECT_EQ(in_hole.kinds.translation[2], K::kMaintaining);
  EXPECT_DOUBLE_EQ(in_hole.desired.force_n.x(), 0.0);
  const AxisSelection bottom = select_axes(scene().at(V(0, 0, 0.02)), 5.0);
  EXPECT_EQ(bottom.kinds.translation[2], K::kDetachingPlus);
  EXPECT_TRUE(bottom.force_controlled.translation[0]);
}

TEST(SelectAxes, FreeEverythingIsPositionControlled) {
  const AxisSelection s = select_axes(contact::ContactRelation{}, 5.0);
  for (bool f : s.force_controlled.rotation) EXPECT_FALSE(f);
  for (bool f : s.force_controlled.translation) EXPECT_FALSE(f);
}

TEST(PlanTask, PutDownSlideAndInsertBecomeCommands) {
  const std::vector<contact::ContactRelation> states = {scene().at(V(0.032, 0, 0.10)), scene().at(V(0.032, 0, 0.06)),
                                                        scene().at(V(0, 0, 0.04)), scene().at(V(0, 0, 0.02))};
  using contact::SubSkill;
  const std::vector<TaskTransition> transitions = {
      transition(0, 1, contact::SubSkill::kMakeContactTranslation, V(0, 0, -1)),
      transition(1, 2, contact::SubSkill::kSlideTranslation, V(-1, 0, 0)),
      transition(2, 3, contact::SubSkill::kMakeContactTranslation, V(0, 0, -1))};
  const Plan plan = plan_task(states, transitions);
  ASSERT_EQ(plan.steps.size(), 3u);
  // Each kind's own conditions: a make-contact ends at its counter-force, a slide by its drag
  // (or its face giving way) and fails pushed back.
  EXPECT_EQ(plan.steps[0].ends, (std::vector<skill::EndCondition>{skill::CounterForce{4.0}}));
  EXPECT_EQ(plan.steps[1].ends, (std::vector<skill::EndCondition>{skill::NormalDrag{2.0}, skill::PressGaveWay{0.003}}));
  EXPECT_EQ(plan.steps[1].failures, (std::vector<skill::FailCondition>{skill::AgainstMotion{15.0}}));
  EXPECT_FALSE(plan.steps[1].axes.force_controlled.translation[0]);  // x: the slide's own direction
  EXPECT_TRUE(plan.steps[1].axes.force_controlled.translation[2]);   // z: pressed on the face
  EXPECT_FALSE(plan.steps[2].axes.force_controlled.translation[2]);  // z: the insertion's direction
  EXPECT_TRUE(plan.steps[2].axes.force_controlled.translation[0]);   // x, y: walls, zero force
  EXPECT_EQ(
      skill::describe(plan.steps[1]),
      "slide in translation along (-1.00, 0.00, 0.00) at 10.0 mm/s: T x pos y pos z F+5.0 | R x F+0.0 y F+0.0 z pos; "
      "ends at normal drag below 2.0 N, or the press giving way 3.0 mm; fails at 15.0 N against the motion");
}

// The blind way: the peg slid on the top face until its edge is over the hole's (singular, its
// sides in line with the hole's walls), then dropped in. The drop keeps the top face's press and
// the slide's position axes, which run to where the peg stood in the hole's mouth.
TEST(PlanTask, TheDropFromTheRimPressesOnTheTopFaceAndRunsToTheMouth) {
  const std::vector<contact::ContactRelation> states = {scene().at(V(0.0297, 0, 0.06)), scene().at(V(0, 0, 0.0599))};
  ASSERT_TRUE(states[0].singular());
  TaskTransition drop = transition(0, 1, contact::SubSkill::kSingularMaintainingToConstraining, V(0, 0, -1));
  drop.target_position_m = V(0, 0, 0.0599);
  drop.demonstrated_distance_m = 0.0297;
  const Plan plan = plan_task(states, {drop});
  ASSERT_EQ(plan.steps.size(), 1u);
  const skill::SkillCommand& c = plan.steps[0];
  EXPECT_EQ(c.ends, (std::vector<skill::EndCondition>{skill::PressGaveWay{0.003}}));
  EXPECT_TRUE(c.failures.empty());
  ASSERT_TRUE(c.target_position_m);
  EXPECT_TRUE(c.target_position_m->isApprox(V(0, 0, 0.0599)));
  EXPECT_FALSE(c.axes.force_controlled.translation[0]);
  EXPECT_FALSE(c.axes.force_controlled.translation[1]);
  EXPECT_TRUE(c.axes.force_controlled.translation[2]);  // pressed on the top face, also as it drops
  EXPECT_DOUBLE_EQ(c.axes.desired.force_n.z(), PlannerOptions{}.drop_press_force_n);
}

// The tilted way: the peg on the edge of its bottom, turned flat about it. The command turns about
// the demonstrated axis at the planner's rate, by position about that axis, pressing the edge,
// and ends at the counter-torque the press gives on the face's lever.
TEST(PlanTask, TheTurnOntoTheFaceIsARotationMakeContact) {
  const std::vector<contact::ContactRelation> states = {scene().at(V(0.032, 0, 0.0618)), scene().at(V(0.032, 0, 0.06))};
  TaskTransition turn = transition(0, 1, contact::SubSkill::kMakeContactRotation, V::Zero());
  turn.rotation_axis = V::UnitY();
  turn.axis_point_m = V(0.017, 0, 0.06);
  turn.demonstrated_distance_m = 0.15;
  const PlannerOptions o;
  const Plan plan = plan_task(states, {turn}, o);
  ASSERT_EQ(plan.steps.size(), 1u);
  const skill::SkillCommand& c = plan.steps[0];
  EXPECT_TRUE(c.turns());
  EXPECT_DOUBLE_EQ(c.speed_m_s, o.turn_speed_rad_s);
  EXPECT_TRUE(c.axis_point_m.isApprox(V(0.017, 0, 0.06)));
  EXPECT_FALSE(c.axes.force_controlled.rotation[1]);  // the turn itself, by position
  ASSERT_EQ(c.ends.size(), 1u);
  const auto* end = std::get_if<skill::CounterTorque>(&c.ends[0]);
  ASSERT_NE(end, nullptr);
  // The flat face's corners lie 0 and 30 mm from the hinge: half the press on a 15 mm lever.
  EXPECT_NEAR(end->torque_nm, o.end_torque_fraction * o.press_force_n * 0.015, 1e-3);
  EXPECT_EQ(c.problem(), "");
}

// Recognised from a live demonstration: the peg seen free for a frame as it dropped into the
// hole's mouth (no sub-skill into the in-hole state), then pushed down the hole.
TEST(PlanTask, AMoveStraightOnIntoAMakeContactIsPartOfIt) {
  const std::vector<contact::ContactRelation> states = {scene().at(V(0, 0, 0.10)), scene().at(V(0, 0, 0.05)),
                                                        scene().at(V(0, 0, 0.02))};
  TaskTransition drop = transition(0, 1, contact::SubSkill::kNone, V(0, 0, -1));
  drop.demonstrated_distance_m = 0.008;
  drop.target_position_m = V(0, 0, 0.05);
  TaskTransition down = transition(1, 2, contact::SubSkill::kMakeContactTranslation, V(0, 0, -1));
  down.demonstrated_distance_m = 0.03;
  const Plan plan = plan_task(states, {drop, down});
  ASSERT_EQ(plan.steps.size(), 1u) << "the drop is not a position-controlled move of its own";
  EXPECT_EQ(plan.steps[0].kind, contact::SubSkill::kMakeContactTranslation);
  EXPECT_NEAR(plan.steps[0].expected_distance_m, 0.038, 1e-12);
  // Sideways into a make-contact downwards, the move stays a move.
  drop.direction = V(1, 0, 0);
  EXPECT_EQ(plan_task(states, {drop, down}).steps.size(), 2u);
}

TEST(PlanTask, ATransitionWithoutADirectionIsRefused) {
  const std::vector<contact::ContactRelation> states(2);
  const std::vector<TaskTransition> transitions = {
      transition(0, 1, contact::SubSkill::kMakeContactTranslation, V::Zero())};
  EXPECT_THROW(plan_task(states, transitions), std::invalid_argument);
}

TEST(TaskInput, StartsShortOfTheFirstContactAndMovesThereFree) {
  std::vector<DemonstratedState> states(2);
  Eigen::Isometry3d on = Eigen::Isometry3d::Identity();
  on.translation() = Eigen::Vector3d(0.01, 0.02, 0.06);
  states[0].pose = Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.1, 0.3));
  states[1].pose = on;
  contact::DetectedContact c;
  c.element.normal = Eigen::Vector3d::UnitZ();
  states[1].relation.contacts.push_back(c);
  std::vector<DemonstratedTransition> transitions(1);
  transitions[0].to_state = 1;
  transitions[0].plan.sub_skill = contact::SubSkill::kMakeContactTranslation;
  transitions[0].plan.direction = Eigen::Vector3d(-0.6, -0.3, -0.74).normalized();
  const TaskInput in = task_input(states, transitions, 0.015);
  // Straight down onto the face it touches (eq. 5.5 for a first contact), not the person's diagonal.
  EXPECT_TRUE(in.transitions[0].direction.isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(in.start_pose.translation().isApprox(Eigen::Vector3d(0.01, 0.02, 0.075)));
  EXPECT_DOUBLE_EQ(in.transitions[0].demonstrated_distance_m, 0.015);
  const skill::SkillCommand move = move_to(in.start_pose, in.transitions[0].direction, 0.03, 30);
  EXPECT_TRUE(move.starts_free);
  EXPECT_EQ(move.kind, contact::SubSkill::kNone);
  EXPECT_THAT(skill::describe(move), HasSubstr("to (10.0, 20.0, 75.0) mm; ends at the demonstrated end"));
  states[1].pose.reset();
  EXPECT_THROW(task_input(states, transitions, 0.015), std::invalid_argument);
  EXPECT_THROW(task_input(states, {}, 0.015), std::invalid_argument);
}

// Over the hole the peg touches nothing, so its pose is the camera's alone; in the hole its
// contacts corrected it. The move over the hole aims across the insertion where the peg then
// stood in the hole, at the height it was demonstrated.
TEST(TaskInput, AMoveOverTheHoleAimsWhereThePegThenStoodInIt) {
  const auto at = [](double x, double y, double z) {
    return std::optional<Eigen::Isometry3d>(Eigen::Isometry3d(Eigen::Translation3d(x, y, z)));
  };
  contact::DetectedContact c;
  c.element.normal = Eigen::Vector3d::UnitZ();
  const std::vector<DemonstratedState> states = {
      {{}, at(0.03, 0, 0.1)},                                  // free, above the block
      {contact::ContactRelation{{c}}, at(0.03, 0, 0.06)},      // on the top face
      {{}, at(0.005, 0.001, 0.061)},                           // over the hole, seen 5 mm off
      {contact::ContactRelation{{c, c}}, at(0, 0, 0.058)},     // in its mouth
      {contact::ContactRelation{{c, c, c}}, at(0, 0, 0.02)}};  // at the bottom
  std::vector<DemonstratedTransition> transitions(4);
  for (size_t i = 0; i < 4; ++i) {
    transitions[i].from_state = i;
    transitions[i].to_state = i + 1;
  }
  for (size_t i : {0u, 3u}) {
    transitions[i].plan.sub_skill = contact::SubSkill::kMakeContactTranslation;
    transitions[i].plan.direction = -Eigen::Vector3d::UnitZ();
  }
  const TaskInput in = task_input(states, transitions, 0.015);
  ASSERT_TRUE(in.transitions[1].target_position_m);
  EXPECT_TRUE(in.transitions[1].target_position_m->isApprox(Eigen::Vector3d(0, 0, 0.061), 1e-9))
      << in.transitions[1].target_position_m->transpose();
}

}  // namespace
}  // namespace mitori::planner
