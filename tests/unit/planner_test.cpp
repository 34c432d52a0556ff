// The planner's core on the thesis's peg-in-hole, the states made from the shipped models: the
// position/force selection of 5.2 per state, and the plan's commands (directions, pressing
// forces, end conditions).
#include <gtest/gtest.h>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/planner/plan.hpp"

namespace mitori::planner {
namespace {

using V = Eigen::Vector3d;
using K = AxisKind;

struct Scene {
  contact::Polyhedron peg = contact::Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/peg.off");
  contact::Polyhedron block = contact::Polyhedron::load(std::string(MITORI_MODELS_DIR) + "/holed_block.off");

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
  EXPECT_EQ(s.kinds[3], K::kMaintaining);
  EXPECT_EQ(s.kinds[4], K::kMaintaining);
  EXPECT_EQ(s.kinds[5], K::kDetachingPlus);
  EXPECT_DOUBLE_EQ(s.desired_wrench[5], 5.0);  // the face pushes the peg up: it is pressed down
  EXPECT_TRUE(s.force_controlled[0]);          // tilting lifts it off: zero torque, it sits flat
  EXPECT_TRUE(s.force_controlled[1]);
  EXPECT_DOUBLE_EQ(s.desired_wrench[0], 0.0);
  EXPECT_FALSE(s.force_controlled[2]);         // turning on the face keeps the contact
}

TEST(SelectAxes, InTheHoleTheWallsGetZeroForceAndTheBottomIsPressed) {
  const AxisSelection in_hole = select_axes(scene().at(V(0, 0, 0.04)), 5.0);
  EXPECT_EQ(in_hole.kinds[3], K::kConstraining);
  EXPECT_EQ(in_hole.kinds[4], K::kConstraining);
  EXPECT_EQ(in_hole.kinds[5], K::kMaintaining);
  EXPECT_DOUBLE_EQ(in_hole.desired_wrench[3], 0.0);
  const AxisSelection bottom = select_axes(scene().at(V(0, 0, 0.02)), 5.0);
  EXPECT_EQ(bottom.kinds[5], K::kDetachingPlus);
  EXPECT_TRUE(bottom.force_controlled[3]);
}

TEST(SelectAxes, FreeEverythingIsPositionControlled) {
  const AxisSelection s = select_axes(contact::ContactRelation{}, 5.0);
  for (bool f : s.force_controlled) EXPECT_FALSE(f);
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
  EXPECT_GT(plan.steps[0].end_force_n, 0.0);
  EXPECT_GT(plan.steps[1].end_drag_n, 0.0);
  EXPECT_FALSE(plan.steps[1].axes.force_controlled[3]);  // x: the slide's own direction
  EXPECT_TRUE(plan.steps[1].axes.force_controlled[5]);   // z: pressed on the face
  EXPECT_FALSE(plan.steps[2].axes.force_controlled[5]);  // z: the insertion's direction
  EXPECT_TRUE(plan.steps[2].axes.force_controlled[3]);   // x, y: walls, zero force
  EXPECT_EQ(describe(plan.steps[1]),
            "slide in translation along (-1.00, 0.00, 0.00) at 10.0 mm/s: T x pos y pos z F+5.0 | R x F+0.0 y F+0.0 z pos; "
            "ends below 2.0 N drag");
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
  const std::vector<TaskTransition> transitions = {transition(0, 1, contact::SubSkill::kMakeContactTranslation, V::Zero())};
  EXPECT_THROW(plan_task(states, transitions), std::invalid_argument);
}

}  // namespace
}  // namespace mitori::planner
