// The IDL bridge: every type it converts comes back from the data model as it went in, a
// command from the network with a bad field is refused with the field named, and what task
// recognition writes of a task model is what the planner reads back.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mitori/bridge/control.hpp"
#include "mitori/bridge/geometry.hpp"
#include "mitori/bridge/skill.hpp"
#include "mitori/bridge/task.hpp"
#include "mitori/idl/traits.hpp"
#include "mitori/skill/kinds.hpp"

namespace mitori::bridge {
namespace {

using ::testing::HasSubstr;
using V = Eigen::Vector3d;

// A value no enumerator has, as a foreign writer may send it.
template <class E>
E foreign(int32_t v) {
  static_assert(sizeof(E) == sizeof v);
  E e;
  std::memcpy(&e, &v, sizeof e);
  return e;
}

skill::SkillCommand slide() {
  skill::SkillCommand c;
  c.transition_index = 3;
  c.kind = contact::SubSkill::kSlideTranslation;
  c.direction = V(-0.6, 0.8, 0.0);
  c.rotation_axis = V(0, 0, 1);
  c.axis_point_m = V(0.01, 0, 0);
  c.axes.force_controlled.rotation = {true, true, false};
  c.axes.force_controlled.translation = {false, false, true};
  c.axes.desired = spatial::Wrench::of(V(0, 0, 5.0), V(0.1, 0, 0));
  c.speed_m_s = 0.01;
  c.ends = {skill::NormalDrag{2.0}, skill::PressGaveWay{0.003}, skill::Travelled{0.006}};
  c.failures = {skill::AgainstMotion{15.0}};
  c.target_position_m = V(0.01, -0.02, 0.06);
  c.target_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, V::UnitZ()));
  c.expected_distance_m = 0.006;
  c.timeout_s = 20;
  c.starts_free = false;
  return c;
}

void expect_same(const skill::SkillCommand& out, const skill::SkillCommand& in) {
  EXPECT_EQ(out.transition_index, in.transition_index);
  EXPECT_EQ(out.kind, in.kind);
  EXPECT_EQ(out.direction, in.direction);
  EXPECT_EQ(out.rotation_axis, in.rotation_axis);
  EXPECT_EQ(out.axis_point_m, in.axis_point_m);
  EXPECT_EQ(out.axes.force_controlled, in.axes.force_controlled);
  EXPECT_EQ(out.axes.desired, in.axes.desired);
  EXPECT_EQ(out.speed_m_s, in.speed_m_s);
  EXPECT_EQ(out.ends, in.ends);
  EXPECT_EQ(out.failures, in.failures);
  EXPECT_EQ(out.target_position_m, in.target_position_m);
  ASSERT_EQ(out.target_orientation.has_value(), in.target_orientation.has_value());
  if (in.target_orientation) {
    EXPECT_EQ(out.target_orientation->coeffs(), in.target_orientation->coeffs());
  }
  EXPECT_EQ(out.expected_distance_m, in.expected_distance_m);
  EXPECT_EQ(out.starts_free, in.starts_free);
  EXPECT_EQ(out.timeout_s, in.timeout_s);
}

TEST(BridgeSkillCommand, ComesBackFieldForField) {
  const skill::SkillCommand in = slide();
  mitori_skill_SubSkillCommand wire{};
  to_idl(in, wire);
  skill::SkillCommand out;
  ASSERT_EQ(from_idl(wire, out), std::nullopt);
  expect_same(out, in);
}

// Every condition of the model, each kind with its value, in their order.
TEST(BridgeSkillCommand, EveryConditionKindComesBack) {
  skill::SkillCommand in = slide();
  in.ends = {skill::CounterForce{4.5}, skill::NormalDrag{2.5},  skill::PressGaveWay{0.004},
             skill::AtTarget{2e-5},    skill::Travelled{0.007}, skill::ContactLeft{0.6}};
  in.failures = {skill::EarlyContact{26}, skill::PressLost{0.25}};
  ASSERT_LE(in.ends.size() + in.failures.size(), mitori_skill_MAX_CONDITIONS);
  mitori_skill_SubSkillCommand wire{};
  to_idl(in, wire);
  skill::SkillCommand out;
  ASSERT_EQ(from_idl(wire, out), std::nullopt);
  EXPECT_EQ(out.ends, in.ends);
  EXPECT_EQ(out.failures, in.failures);
  in.failures = {skill::AgainstMotion{16}};
  to_idl(in, wire);
  ASSERT_EQ(from_idl(wire, out), std::nullopt);
  EXPECT_EQ(out.failures, in.failures);
  // Appended to the data model's kinds later, still an end (the ends come before the failures).
  in.ends = {skill::CounterTorque{0.03}};
  to_idl(in, wire);
  ASSERT_EQ(from_idl(wire, out), std::nullopt);
  EXPECT_EQ(out.ends, in.ends);
}

TEST(BridgeSkillCommand, EveryKindHasADataModelValueAndComesBack) {
  for (const auto& k : skill::kinds()) {
    const auto back = from_idl(to_idl(k.kind));
    ASSERT_TRUE(back) << contact::to_string(k.kind);
    EXPECT_EQ(*back, k.kind);
  }
  EXPECT_FALSE(from_idl(foreign<mitori_task_SubSkillKind>(99)));
}

TEST(BridgeSkillCommand, MoreConditionsThanTheDataModelHoldsIsABug) {
  skill::SkillCommand c = slide();
  c.ends.assign(mitori_skill_MAX_CONDITIONS + 1, skill::Travelled{0.01});
  mitori_skill_SubSkillCommand wire{};
  EXPECT_THROW(to_idl(c, wire), std::length_error);
}

TEST(BridgeSkillCommand, ABadCommandIsRefusedWithItsField) {
  const auto refused = [](auto&& spoil) {
    mitori_skill_SubSkillCommand wire{};
    to_idl(slide(), wire);
    spoil(wire);
    skill::SkillCommand out;
    return from_idl(wire, out).value_or("accepted");
  };
  EXPECT_EQ(refused([](auto&) {}), "accepted");
  EXPECT_THAT(refused([](auto& w) { w.direction.x = NAN; }), HasSubstr("direction"));
  EXPECT_THAT(refused([](auto& w) { w.direction.x = 3; }), HasSubstr("direction"));
  EXPECT_THAT(refused([](auto& w) { w.speed_m_s = 0; }), HasSubstr("speed"));
  EXPECT_THAT(refused([](auto& w) { w.speed_m_s = 2; }), HasSubstr("speed"));
  EXPECT_THAT(refused([](auto& w) { w.timeout_s = -1; }), HasSubstr("timeout"));
  EXPECT_THAT(refused([](auto& w) { w.desired_wrench[5] = INFINITY; }), HasSubstr("wrench"));
  EXPECT_THAT(refused([](auto& w) { w.target_orientation.w = 2; }), HasSubstr("target_orientation"));
  EXPECT_THAT(refused([](auto& w) { w.target_position_m.z = NAN; }), HasSubstr("target_position_m"));
  EXPECT_THAT(refused([](auto& w) { w.kind = mitori_task_SKILL_SLIDE_ROTATION; }), HasSubstr("rotation"));
  EXPECT_THAT(refused([](auto& w) { w.kind = foreign<mitori_task_SubSkillKind>(42); }), HasSubstr("kind 42"));
  EXPECT_THAT(refused([](auto& w) { w.conditions[0].value = -1; }), HasSubstr("normal drag"));
  EXPECT_THAT(refused([](auto& w) { w.conditions[0].kind = foreign<mitori_skill_ConditionKind>(77); }),
              HasSubstr("condition 0"));
  EXPECT_THAT(refused([](auto& w) { w.condition_count = 200; }), HasSubstr("condition_count"));
  EXPECT_THAT(refused([](auto& w) { std::swap(w.conditions[0], w.conditions[3]); }), HasSubstr("ends come first"));
  EXPECT_THAT(refused([](auto& w) {
                w.conditions[0] = {mitori_skill_END_AT_TARGET, 1e-5};
                w.has_target_position = false;
              }),
              HasSubstr("target"));
}

TEST(BridgeStatus, ComesBackFieldForField) {
  for (auto state : {skill::State::kAccepted, skill::State::kRunning, skill::State::kSucceeded, skill::State::kFailed,
                     skill::State::kAborted}) {
    const skill::Status in{77, state, 0.4, spatial::Wrench::of(V(1, 2, 3), V(0.1, 0.2, 0.3)), "counter-force 4.1 N"};
    mitori_skill_SubSkillStatus wire{};
    to_idl(in, wire);
    skill::Status out;
    ASSERT_EQ(from_idl(wire, out), std::nullopt);
    EXPECT_EQ(out, in) << skill::to_string(state);
  }
}

TEST(BridgeStatus, ABadStatusIsRefused) {
  mitori_skill_SubSkillStatus wire{};
  to_idl(skill::Status{}, wire);
  skill::Status out;
  wire.progress = 1.5;
  EXPECT_THAT(from_idl(wire, out).value_or(""), HasSubstr("progress"));
  wire.progress = 0;
  wire.state = foreign<mitori_skill_SkillState>(9);
  EXPECT_THAT(from_idl(wire, out).value_or(""), HasSubstr("state 9"));
}

TEST(BridgePlan, EveryStepComesBack) {
  skill::SkillCommand insert = slide();
  insert.kind = contact::SubSkill::kMakeContactTranslation;
  insert.target_position_m.reset();
  insert.ends = {skill::CounterForce{4.0}};
  insert.failures = {skill::EarlyContact{25.0}, skill::PressLost{0.2}};
  const std::vector<skill::SkillCommand> in = {slide(), insert};
  std::vector<mitori_skill_SubSkillCommand> steps(in.size());
  for (size_t i = 0; i < in.size(); ++i) to_idl(in[i], steps[i]);
  mitori_skill_SkillPlan wire{};
  idl::borrow_sequence(wire.steps, std::span<mitori_skill_SubSkillCommand>(steps));
  std::vector<skill::SkillCommand> out;
  ASSERT_EQ(from_idl(wire, out), std::nullopt);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) expect_same(out[i], in[i]);
  steps[1].speed_m_s = -1;
  EXPECT_THAT(from_idl(wire, out).value_or(""), HasSubstr("step 1"));
}

TEST(BridgeGeometry, VectorsPosesQuaternionsAndWrenchesComeBack) {
  const V v(0.1, -0.2, 0.3);
  EXPECT_EQ(from_idl(to_idl(v)), v);
  Eigen::Isometry3d pose = Eigen::Translation3d(0.1, 0.2, 0.3) * Eigen::AngleAxisd(0.7, V(1, 2, 3).normalized());
  EXPECT_TRUE(from_idl(to_idl(pose)).isApprox(pose, 1e-12));
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, V::UnitY()));
  EXPECT_EQ(from_idl(to_idl(q)).coeffs(), q.coeffs());
  const auto w = spatial::Wrench::of(V(1, 2, 3), V(4, 5, 6));
  const mitori_common_Wrench wire = to_idl(w);
  EXPECT_EQ(wire.force_n.z, 3.0);  // the data model names the halves as the type does
  EXPECT_EQ(wire.torque_nm.x, 4.0);
  EXPECT_EQ(from_idl(wire), w);
}

TEST(BridgeControl, AnArmSetpointComesBack) {
  arm::Setpoint in;
  in.seq = 12;
  in.stamp_ns = 1000;
  in.valid_until_ns = 3000;
  for (auto mode : {arm::Mode::kHold, arm::Mode::kJointPosition, arm::Mode::kCartesianPose}) {
    in.mode = mode;
    for (int i = 0; i < robot::kJoints; ++i) in.q_rad[i] = 0.1 * i;
    in.base_p_tcp_m = V(0.5, 0.1, 0.2);
    in.base_q_tcp_wxyz = Eigen::Vector4d(0, 1, 0, 0);
    mitori_control_ArmSetpoint wire{};
    to_idl(in, wire);
    const arm::Setpoint out = from_idl(wire);
    EXPECT_EQ(out.seq, in.seq);
    EXPECT_EQ(out.stamp_ns, in.stamp_ns);
    EXPECT_EQ(out.valid_until_ns, in.valid_until_ns);
    EXPECT_EQ(out.mode, in.mode);
    EXPECT_EQ(out.q_rad, in.q_rad);
    EXPECT_EQ(out.base_p_tcp_m, in.base_p_tcp_m);
    EXPECT_EQ(out.base_q_tcp_wxyz, in.base_q_tcp_wxyz);
  }
  EXPECT_EQ(from_idl(foreign<mitori_control_ArmMode>(17)), arm::Mode::kUnknown);
  EXPECT_EQ(to_idl(arm::Mode::kUnknown), mitori_control_ARM_HOLD);
}

TEST(BridgeControl, AHandSetpointComesBack) {
  hand::Setpoint in;
  in.seq = 4;
  in.stamp_ns = 10;
  in.valid_until_ns = 20;
  in.finger_count = 4;
  in.grasp_force_n = 12.5;
  for (size_t i = 0; i < hand::kMaxFingers; ++i) in.q_rad[i] = {0.1 * double(i), 0.2, 0.3};
  for (auto mode : {hand::Mode::kHold, hand::Mode::kPosition, hand::Mode::kGrasp, hand::Mode::kRelease}) {
    in.mode = mode;
    mitori_control_HandSetpoint wire{};
    to_idl(in, wire);
    const hand::Setpoint out = from_idl(wire);
    EXPECT_EQ(out.seq, in.seq);
    EXPECT_EQ(out.stamp_ns, in.stamp_ns);
    EXPECT_EQ(out.valid_until_ns, in.valid_until_ns);
    EXPECT_EQ(out.mode, in.mode);
    EXPECT_EQ(out.finger_count, in.finger_count);
    EXPECT_EQ(out.q_rad, in.q_rad);
    EXPECT_EQ(out.grasp_force_n, in.grasp_force_n);
  }
  EXPECT_EQ(from_idl(foreign<mitori_control_HandMode>(17)), hand::Mode::kUnknown);
}

// What task recognition writes is what the planner reads: contacts, singularity, poses,
// transitions with their sub-skills and directions.
TEST(BridgeTaskModel, WhatRecognitionWritesThePlannerReadsBack) {
  task_recognition::TaskModel model;
  model.states.resize(3);
  contact::DetectedContact on_face;
  on_face.element.type = contact::ContactType::kVertexFace;
  on_face.element.point = V(0.01, 0.02, 0.06);
  on_face.element.normal = V(0, 0, 1);
  on_face.grasped_feature = 2;
  on_face.environment_feature = -1;
  contact::DetectedContact crossing;
  crossing.element.type = contact::ContactType::kEdgeEdge;
  crossing.element.point = V(0.0, 0.01, 0.06);
  crossing.element.normal = V(0, 1, 0);
  crossing.element.edge_grasped = V(1, 0, 0);
  crossing.element.edge_environment = V(0, 0, 1);
  crossing.grasped_feature = 5;
  crossing.environment_feature = 7;
  model.states[1].relation.contacts = {on_face};
  model.states[2].relation.contacts = {on_face, crossing};
  model.states[2].analysis.singular = true;
  for (size_t i = 0; i < 3; ++i) {
    model.states[i].environment_T_grasped =
        Eigen::Translation3d(0.01 * double(i), 0, 0.1) * Eigen::AngleAxisd(0.1 * double(i), V::UnitZ());
    model.states[i].first_frame = 10 * i;
  }
  model.transitions.resize(2);
  const auto transition = [](size_t from, contact::SubSkill kind, const V& direction, const V& axis, const V& point) {
    task_recognition::RecognisedTransition t;
    t.from_state = from;
    t.to_state = from + 1;
    t.plan.sub_skill = kind;
    t.plan.direction = direction;
    t.plan.rotation_axis = axis;
    t.plan.axis_point_m = point;
    return t;
  };
  model.transitions[0] = transition(0, contact::SubSkill::kMakeContactTranslation, V(0, 0, -1), V::Zero(), V::Zero());
  model.transitions[1] = transition(1, contact::SubSkill::kSlideTranslation, V(-1, 0, 0), V(0, 0, 1), V(0.01, 0, 0));

  TaskModelStorage storage;
  mitori_task_TaskModel wire{};
  ASSERT_TRUE(to_idl(model, storage, wire));
  const planner::DemonstratedTask back = from_idl(wire);

  ASSERT_EQ(back.states.size(), model.states.size());
  for (size_t i = 0; i < model.states.size(); ++i) {
    const auto& in = model.states[i];
    const auto& out = back.states[i];
    ASSERT_EQ(out.relation.contacts.size(), in.relation.contacts.size()) << "state " << i;
    for (size_t k = 0; k < in.relation.contacts.size(); ++k) {
      const auto& a = in.relation.contacts[k];
      const auto& b = out.relation.contacts[k];
      EXPECT_EQ(b.element.type, a.element.type);
      EXPECT_EQ(b.element.point, a.element.point);
      EXPECT_EQ(b.element.normal, a.element.normal);
      EXPECT_EQ(b.element.edge_grasped, a.element.edge_grasped);
      EXPECT_EQ(b.element.edge_environment, a.element.edge_environment);
      EXPECT_EQ(b.grasped_feature, a.grasped_feature);
      EXPECT_EQ(b.environment_feature, a.environment_feature);
    }
    EXPECT_EQ(out.relation.singular(), in.analysis.singular) << "state " << i;
    ASSERT_TRUE(out.pose);
    EXPECT_TRUE(out.pose->isApprox(in.environment_T_grasped, 1e-12)) << "state " << i;
  }
  ASSERT_EQ(back.transitions.size(), model.transitions.size());
  for (size_t i = 0; i < model.transitions.size(); ++i) {
    const auto& in = model.transitions[i];
    const auto& out = back.transitions[i];
    EXPECT_EQ(out.from_state, in.from_state);
    EXPECT_EQ(out.to_state, in.to_state);
    EXPECT_EQ(out.plan.sub_skill, in.plan.sub_skill);
    EXPECT_EQ(out.plan.direction, in.plan.direction);
    EXPECT_EQ(out.plan.rotation_axis, in.plan.rotation_axis);
    EXPECT_EQ(out.plan.axis_point_m, in.plan.axis_point_m);
  }
  // Without one pose per state, the states have none.
  wire.state_poses._length = 1;
  EXPECT_FALSE(from_idl(wire).states[0].pose);
}

}  // namespace
}  // namespace mitori::bridge
