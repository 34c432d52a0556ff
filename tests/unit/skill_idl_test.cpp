// The two ends of skill_command and task_model: a plan's command survives the data model
// field for field, a command from the network with a bad field is refused with the field
// named, and a task model from the mesh gives the planner the states, poses and sub-skills.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "mitori/idl/geometry.hpp"
#include "mitori/idl/traits.hpp"
#include "skill_command_idl.hpp"
#include "task_model_from_idl.hpp"

namespace mitori::planner {
namespace {

using ::testing::HasSubstr;

SkillCommand slide() {
  SkillCommand c;
  c.transition_index = 3;
  c.kind = contact::SubSkill::kSlideTranslation;
  c.direction = Eigen::Vector3d(-0.6, 0.8, 0.0);
  c.axes.force_controlled = {true, true, false, false, false, true};
  c.axes.desired_wrench = {0, 0, 0, 0, 0, 5.0};
  c.speed_m_s = 0.01;
  c.end_drag_n = 2.0;
  c.end_distance_m = 0.006;
  c.target_position_m = Eigen::Vector3d(0.01, -0.02, 0.06);
  c.target_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  c.timeout_s = 20;
  c.starts_free = false;
  return c;
}

TEST(SkillCommandIdl, ACommandComesBackFieldForField) {
  const SkillCommand in = slide();
  mitori_skill_SubSkillCommand wire{};
  to_idl(in, wire);
  SkillCommand out;
  ASSERT_EQ(from_idl(wire, out), std::nullopt);
  EXPECT_EQ(out.transition_index, in.transition_index);
  EXPECT_EQ(out.kind, in.kind);
  EXPECT_TRUE(out.direction.isApprox(in.direction));
  EXPECT_EQ(out.axes.force_controlled, in.axes.force_controlled);
  EXPECT_EQ(out.axes.desired_wrench, in.axes.desired_wrench);
  EXPECT_EQ(out.end_drag_n, in.end_drag_n);
  EXPECT_EQ(out.end_distance_m, in.end_distance_m);
  ASSERT_TRUE(out.target_position_m && out.target_orientation);
  EXPECT_TRUE(out.target_position_m->isApprox(*in.target_position_m));
  EXPECT_TRUE(out.target_orientation->isApprox(*in.target_orientation));
  EXPECT_EQ(out.expected_distance_m, 0.0);
  EXPECT_FALSE(out.starts_free);
  EXPECT_EQ(out.timeout_s, in.timeout_s);
}

TEST(SkillCommandIdl, ABadCommandIsRefusedWithItsField) {
  const auto refused = [](auto&& spoil) {
    mitori_skill_SubSkillCommand wire{};
    to_idl(slide(), wire);
    spoil(wire);
    SkillCommand out;
    return from_idl(wire, out).value_or("accepted");
  };
  EXPECT_THAT(refused([](auto& w) { w.direction.x = NAN; }), HasSubstr("direction"));
  EXPECT_THAT(refused([](auto& w) { w.direction.x = 3; }), HasSubstr("direction"));
  EXPECT_THAT(refused([](auto& w) { w.speed_m_s = 0; }), HasSubstr("speed"));
  EXPECT_THAT(refused([](auto& w) { w.speed_m_s = 2; }), HasSubstr("speed"));
  EXPECT_THAT(refused([](auto& w) { w.timeout_s = -1; }), HasSubstr("timeout"));
  EXPECT_THAT(refused([](auto& w) { w.desired_wrench[5] = INFINITY; }), HasSubstr("wrench"));
  EXPECT_THAT(refused([](auto& w) { w.target_orientation.w = 2; }), HasSubstr("target_orientation"));
  EXPECT_THAT(refused([](auto& w) { w.target_position_m.z = NAN; }), HasSubstr("target_position_m"));
  EXPECT_THAT(refused([](auto& w) { w.kind = mitori_task_SKILL_SLIDE_ROTATION; }), HasSubstr("rotation"));
}

TEST(TaskModelFromIdl, GivesTheStatesPosesAndSubSkills) {
  mitori_task_ContactElement touching{};
  touching.type = mitori_task_CONTACT_VERTEX_FACE;
  touching.grasped_feature_id = 2;
  touching.environment_feature_id = UINT32_MAX;  // none
  touching.point_m = {0.01, 0.02, 0.06};
  touching.normal = {0, 0, 1};
  std::vector<mitori_task_ContactElement> elements{touching};
  std::vector<mitori_task_ContactAnalysis> states(2);
  idl::borrow_sequence(states[1].elements, std::span<mitori_task_ContactElement>(elements));
  states[1].singular = true;
  std::vector<mitori_task_Transition> transitions{{0, 1, mitori_task_SKILL_MAKE_CONTACT_TRANSLATION, {0, 0, -1}, {}, {}}};
  Eigen::Isometry3d above = Eigen::Isometry3d::Identity(), on = Eigen::Isometry3d::Identity();
  above.translation() = Eigen::Vector3d(0.01, 0.02, 0.1);
  on.translation() = Eigen::Vector3d(0.01, 0.02, 0.06);
  std::vector<mitori_task_StatePose> poses{{idl::to_idl(above), 10}, {idl::to_idl(on), 40}};
  mitori_task_TaskModel m{};
  idl::borrow_sequence(m.states, std::span<mitori_task_ContactAnalysis>(states));
  idl::borrow_sequence(m.transitions, std::span<mitori_task_Transition>(transitions));
  idl::borrow_sequence(m.state_poses, std::span<mitori_task_StatePose>(poses));

  const DemonstratedTask t = from_idl(m);
  ASSERT_EQ(t.states.size(), 2u);
  EXPECT_TRUE(t.states[0].relation.contacts.empty());
  ASSERT_EQ(t.states[1].relation.contacts.size(), 1u);
  const auto& c = t.states[1].relation.contacts[0];
  EXPECT_EQ(c.grasped_feature, 2);
  EXPECT_EQ(c.environment_feature, -1);
  EXPECT_TRUE(c.element.normal.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(t.states[1].relation.singular());
  ASSERT_TRUE(t.states[1].pose);
  EXPECT_TRUE(t.states[1].pose->isApprox(on));
  ASSERT_EQ(t.transitions.size(), 1u);
  EXPECT_EQ(t.transitions[0].plan.sub_skill, contact::SubSkill::kMakeContactTranslation);

  // Without one pose per state, the states have none.
  m.state_poses._length = 1;
  EXPECT_FALSE(from_idl(m).states[0].pose);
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
  const SkillCommand move = move_to(in.start_pose, in.transitions[0].direction, 0.03, 30);
  EXPECT_TRUE(move.starts_free);
  EXPECT_EQ(move.kind, contact::SubSkill::kNone);
  EXPECT_THAT(describe(move), HasSubstr("ends at (10.0, 20.0, 75.0) mm"));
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
