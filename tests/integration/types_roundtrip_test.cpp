// Every type of the data model, written through a writer and taken from a reader in another
// participant, comes back field for field (the samples go through CDR serialization).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string_view>
#include <vector>

#include "mitori/mesh/mesh.hpp"
#include "support/test_env.hpp"

// Field-wise equality of the generated C structs, in the global namespace so std::equal
// finds it by argument-dependent lookup.

static bool operator==(const mitori_common_Vec3& a, const mitori_common_Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}
static bool operator==(const mitori_common_Quaternion& a, const mitori_common_Quaternion& b) {
  return a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z;
}
static bool operator==(const mitori_common_Pose& a, const mitori_common_Pose& b) {
  return a.position_m == b.position_m && a.orientation == b.orientation;
}
static bool operator==(const mitori_common_Wrench& a, const mitori_common_Wrench& b) {
  return a.force_n == b.force_n && a.torque_nm == b.torque_nm;
}
static bool operator==(const mitori_common_Stamp& a, const mitori_common_Stamp& b) {
  return a.stamp_ns == b.stamp_ns && a.seq == b.seq;
}
static bool operator==(const mitori_common_Header& a, const mitori_common_Header& b) {
  return a.stamp_ns == b.stamp_ns && a.seq == b.seq && std::string_view(a.frame_id) == std::string_view(b.frame_id);
}
template <class T, size_t N>
static bool same(const T (&a)[N], const T (&b)[N]) {
  return std::equal(std::begin(a), std::end(a), std::begin(b));
}
template <class Seq>
static bool same_seq(const Seq& a, const Seq& b) {
  return a._length == b._length && std::equal(a._buffer, a._buffer + a._length, b._buffer);
}
static bool operator==(const mitori_task_DofCounts& a, const mitori_task_DofCounts& b) {
  return a.maintaining == b.maintaining && a.detaching == b.detaching && a.constraining == b.constraining;
}
static bool operator==(const mitori_task_ContactElement& a, const mitori_task_ContactElement& b) {
  return a.type == b.type && a.grasped_feature_id == b.grasped_feature_id &&
         a.environment_feature_id == b.environment_feature_id && a.point_m == b.point_m && a.normal == b.normal &&
         a.edge_grasped == b.edge_grasped && a.edge_environment == b.edge_environment;
}
static bool operator==(const mitori_task_ContactAnalysis& a, const mitori_task_ContactAnalysis& b) {
  return same_seq(a.elements, b.elements) && a.translation == b.translation && a.rotation == b.rotation &&
         a.motion == b.motion && a.singular == b.singular;
}
static bool operator==(const mitori_task_Transition& a, const mitori_task_Transition& b) {
  return a.from_state == b.from_state && a.to_state == b.to_state && a.sub_skill == b.sub_skill &&
         a.direction == b.direction && a.rotation_axis == b.rotation_axis && a.axis_point_m == b.axis_point_m;
}
static bool operator==(const mitori_control_FingerSetpoint& a, const mitori_control_FingerSetpoint& b) {
  return same(a.joint_position_rad, b.joint_position_rad);
}
static bool operator==(const mitori_control_FingerState& a, const mitori_control_FingerState& b) {
  return same(a.joint_position_rad, b.joint_position_rad) && a.fingertip_wrench == b.fingertip_wrench &&
         a.in_contact == b.in_contact;
}
static bool eq(std::string_view a, std::string_view b) { return a == b; }
static bool operator==(const mitori_task_StatePose& a, const mitori_task_StatePose& b) {
  return a.environment_T_grasped == b.environment_T_grasped && a.first_frame == b.first_frame;
}
static bool operator==(const mitori_skill_SubSkillCommand& a, const mitori_skill_SubSkillCommand& b) {
  return a.command_id == b.command_id && a.header == b.header && eq(a.task_id, b.task_id) &&
         a.transition_index == b.transition_index && a.kind == b.kind && a.direction == b.direction &&
         a.rotation_axis == b.rotation_axis && a.axis_point_m == b.axis_point_m &&
         same(a.force_controlled, b.force_controlled) && same(a.desired_wrench, b.desired_wrench) &&
         a.speed_m_s == b.speed_m_s && a.timeout_s == b.timeout_s && a.condition_count == b.condition_count &&
         std::equal(a.conditions, a.conditions + mitori_skill_MAX_CONDITIONS, b.conditions,
                    [](const auto& x, const auto& y) { return x.kind == y.kind && x.value == y.value; }) &&
         a.has_target_position == b.has_target_position && a.target_position_m == b.target_position_m &&
         a.has_target_orientation == b.has_target_orientation && a.target_orientation == b.target_orientation &&
         a.expected_distance_m == b.expected_distance_m && a.starts_free == b.starts_free;
}

namespace mitori {
namespace {

using namespace std::chrono_literals;
using testing::shipped_qos;
using testing::test_domain;

class Values {
 public:
  double d() { return std::uniform_real_distribution<double>(-10, 10)(rng_); }
  uint32_t u() { return std::uniform_int_distribution<uint32_t>(0, 1'000'000)(rng_); }
  mitori_common_Vec3 v3() { return {d(), d(), d()}; }
  mitori_common_Pose pose() { return {v3(), {d(), d(), d(), d()}}; }
  mitori_common_Wrench wrench() { return {v3(), v3()}; }
  mitori_common_Stamp stamp() { return {1'700'000'000'000'000'000 + u(), u()}; }
  mitori_common_Header header(const char* frame) {
    mitori_common_Header h{};
    h.stamp_ns = 1'700'000'000'000'000'000 + u();
    h.seq = u();
    idl::copy_bounded(h.frame_id, frame);
    return h;
  }

 private:
  std::mt19937_64 rng_{20261213};  // fixed seed: the same samples every run
};

class TypesRoundTrip : public ::testing::Test {
 protected:
  // Writes `in` on `topic` and returns a copy of what the reader takes; the loan's memory
  // is kept alive in `loans_` so sequences inside the copy stay valid.
  template <class T>
  const T& round_trip(const std::string& topic, const T& in) {
    mesh::Writer<T> w(a_, topic);
    auto r = std::make_shared<mesh::Reader<T>>(b_, topic);
    EXPECT_TRUE(w.wait_for_readers(1, 5s));
    EXPECT_TRUE(r->wait_for_writers(1, 5s));
    EXPECT_TRUE(w.write(in));
    for (int attempt = 0; attempt < 50; ++attempt) {
      auto samples = std::make_shared<mesh::Samples<T>>(r->take(100ms));
      for (auto s : *samples) {
        if (s.valid()) {
          const T* out = &s.data;
          keep_.push_back(samples);
          keep_.push_back(r);
          return *out;
        }
      }
    }
    ADD_FAILURE() << "no sample came back on " << topic;
    static T empty{};
    return empty;
  }

  mesh::Participant a_{test_domain(), shipped_qos()};
  mesh::Participant b_{test_domain(), shipped_qos()};
  Values v_;
  std::vector<std::shared_ptr<void>> keep_;  // shared_ptr<void>: type-erased keep-alive only
};

TEST_F(TypesRoundTrip, DepthFrame640x480) {
  std::vector<uint16_t> depth(640 * 480);
  std::mt19937 rng(7);
  for (auto& px : depth) px = static_cast<uint16_t>(rng());
  mitori_sensing_DepthFrame in{};
  idl::copy_bounded(in.camera_id, "camera0");
  in.header = v_.header("camera0_optical");
  in.width = 640;
  in.height = 480;
  in.intrinsics = {v_.d(), v_.d(), v_.d(), v_.d()};
  in.depth_unit_m = 0.001f;
  in.min_valid_m = 0.51f;
  in.max_valid_m = 1.01f;
  idl::borrow_sequence(in.depth, std::span<uint16_t>(depth));
  const auto& out = round_trip("depth_frames", in);
  EXPECT_TRUE(eq(out.camera_id, in.camera_id));
  EXPECT_TRUE(out.header == in.header);
  EXPECT_EQ(out.width, 640u);
  EXPECT_EQ(out.height, 480u);
  EXPECT_EQ(out.intrinsics.fx, in.intrinsics.fx);
  EXPECT_EQ(out.intrinsics.cy, in.intrinsics.cy);
  EXPECT_EQ(out.depth_unit_m, in.depth_unit_m);
  EXPECT_EQ(out.min_valid_m, in.min_valid_m);
  EXPECT_EQ(out.max_valid_m, in.max_valid_m);
  ASSERT_EQ(out.depth._length, depth.size());
  EXPECT_TRUE(std::equal(depth.begin(), depth.end(), out.depth._buffer));
}

TEST_F(TypesRoundTrip, ObjectPose) {
  mitori_perception_ObjectPose in{};
  idl::copy_bounded(in.object_id, "peg");
  in.header = v_.header("world");
  in.role = mitori_perception_ROLE_GRASPED;
  in.world_T_object = v_.pose();
  in.fit_error_m = v_.d();
  in.inlier_count = v_.u();
  const auto& out = round_trip("object_poses", in);
  EXPECT_TRUE(eq(out.object_id, "peg"));
  EXPECT_TRUE(out.header == in.header);
  EXPECT_EQ(out.role, in.role);
  EXPECT_TRUE(out.world_T_object == in.world_T_object);
  EXPECT_EQ(out.fit_error_m, in.fit_error_m);
  EXPECT_EQ(out.inlier_count, in.inlier_count);
}

mitori_task_ContactAnalysis analysis(Values& v, std::vector<mitori_task_ContactElement>& store) {
  store.clear();
  for (auto type : {mitori_task_CONTACT_VERTEX_FACE, mitori_task_CONTACT_FACE_VERTEX, mitori_task_CONTACT_EDGE_EDGE}) {
    store.push_back({type, v.u(), v.u(), v.v3(), v.v3(), v.v3(), v.v3()});
  }
  mitori_task_ContactAnalysis a{};
  idl::borrow_sequence(a.elements, std::span<mitori_task_ContactElement>(store));
  a.translation = {1, 2, 0};
  a.rotation = {0, 1, 2};
  a.motion = {1, 3, 2};
  a.singular = true;
  return a;
}

TEST_F(TypesRoundTrip, ContactState) {
  std::vector<mitori_task_ContactElement> elements;
  mitori_task_ContactState in{};
  idl::copy_bounded(in.grasped_object_id, "peg");
  idl::copy_bounded(in.environment_object_id, "block");
  in.header = v_.header("world");
  in.state_index = 3;
  in.analysis = analysis(v_, elements);
  const auto& out = round_trip("contact_state", in);
  EXPECT_TRUE(eq(out.grasped_object_id, "peg"));
  EXPECT_TRUE(eq(out.environment_object_id, "block"));
  EXPECT_TRUE(out.header == in.header);
  EXPECT_EQ(out.state_index, 3u);
  EXPECT_TRUE(out.analysis == in.analysis);
}

TEST_F(TypesRoundTrip, TaskModel) {
  std::vector<mitori_task_ContactElement> e1;
  std::vector<mitori_task_ContactElement> e2;
  std::vector<mitori_task_ContactAnalysis> states{analysis(v_, e1), analysis(v_, e2)};
  std::vector<mitori_task_Transition> transitions{
      {0, 1, mitori_task_SKILL_SLIDE_TRANSLATION, v_.v3(), v_.v3(), v_.v3()}};
  mitori_task_TaskModel in{};
  idl::copy_bounded(in.task_id, "peg_in_hole");
  in.header = v_.header("world");
  idl::copy_bounded(in.grasped_object_id, "peg");
  idl::copy_bounded(in.environment_object_id, "block");
  idl::borrow_sequence(in.states, std::span<mitori_task_ContactAnalysis>(states));
  idl::borrow_sequence(in.transitions, std::span<mitori_task_Transition>(transitions));
  std::vector<mitori_task_StatePose> poses{{v_.pose(), 12}, {v_.pose(), 40}};
  idl::borrow_sequence(in.state_poses, std::span<mitori_task_StatePose>(poses));
  in.world_T_environment = v_.pose();
  const auto& out = round_trip("task_model", in);
  EXPECT_TRUE(eq(out.task_id, "peg_in_hole"));
  EXPECT_TRUE(out.header == in.header);
  ASSERT_EQ(out.states._length, 2u);
  EXPECT_TRUE(out.states._buffer[0] == states[0]);
  EXPECT_TRUE(out.states._buffer[1] == states[1]);
  ASSERT_EQ(out.transitions._length, 1u);
  EXPECT_TRUE(out.transitions._buffer[0] == transitions[0]);
  ASSERT_EQ(out.state_poses._length, 2u);
  EXPECT_TRUE(out.state_poses._buffer[1] == poses[1]);
  EXPECT_TRUE(out.world_T_environment == in.world_T_environment);
}

TEST_F(TypesRoundTrip, SubSkillCommandAndStatus) {
  mitori_skill_SubSkillCommand cmd{};
  cmd.command_id = 42;
  cmd.header = v_.header("world");
  idl::copy_bounded(cmd.task_id, "peg_in_hole");
  cmd.transition_index = 2;
  cmd.kind = mitori_task_SKILL_SINGULAR_MAINTAINING_TO_CONSTRAINING;
  cmd.direction = v_.v3();
  cmd.rotation_axis = v_.v3();
  cmd.axis_point_m = v_.v3();
  for (int i = 0; i < 6; ++i) {
    cmd.force_controlled[i] = (i % 2) == 0;
    cmd.desired_wrench[i] = v_.d();
  }
  cmd.speed_m_s = v_.d();
  cmd.timeout_s = v_.d();
  cmd.conditions[0] = {mitori_skill_END_COUNTER_FORCE, v_.d()};
  cmd.conditions[1] = {mitori_skill_END_TRAVELLED, v_.d()};
  cmd.conditions[2] = {mitori_skill_FAIL_AGAINST_MOTION, v_.d()};
  cmd.condition_count = 3;
  cmd.has_target_position = true;
  cmd.target_position_m = v_.v3();
  cmd.has_target_orientation = true;
  cmd.target_orientation = v_.pose().orientation;
  cmd.expected_distance_m = v_.d();
  cmd.starts_free = true;
  const auto& c = round_trip("skill_command", cmd);
  EXPECT_EQ(c.command_id, 42u);
  EXPECT_TRUE(c.header == cmd.header);
  EXPECT_TRUE(eq(c.task_id, "peg_in_hole"));
  EXPECT_EQ(c.transition_index, 2u);
  EXPECT_EQ(c.kind, cmd.kind);
  EXPECT_TRUE(c.direction == cmd.direction);
  EXPECT_TRUE(c.rotation_axis == cmd.rotation_axis);
  EXPECT_TRUE(c.axis_point_m == cmd.axis_point_m);
  EXPECT_TRUE(same(c.force_controlled, cmd.force_controlled));
  EXPECT_TRUE(same(c.desired_wrench, cmd.desired_wrench));
  EXPECT_EQ(c.speed_m_s, cmd.speed_m_s);
  EXPECT_EQ(c.condition_count, 3);
  EXPECT_EQ(c.conditions[2].kind, mitori_skill_FAIL_AGAINST_MOTION);
  EXPECT_EQ(c.conditions[2].value, cmd.conditions[2].value);
  EXPECT_EQ(c.timeout_s, cmd.timeout_s);
  EXPECT_TRUE(c == cmd);  // every field, the ones above and the demonstrated target's

  mitori_skill_SkillPlan plan{};
  idl::copy_bounded(plan.task_id, "peg_in_hole");
  plan.header = v_.header("block");
  std::vector<mitori_skill_SubSkillCommand> steps{cmd, cmd};
  steps[1].command_id = 43;
  idl::borrow_sequence(plan.steps, std::span<mitori_skill_SubSkillCommand>(steps));
  const auto& p = round_trip("skill_plan", plan);
  ASSERT_EQ(p.steps._length, 2u);
  EXPECT_EQ(p.steps._buffer[1].command_id, 43u);
  EXPECT_TRUE(p.steps._buffer[0] == cmd);

  mitori_skill_SubSkillStatus st{};
  st.command_id = 42;
  st.header = v_.header("world");
  st.state = mitori_skill_SKILL_FAILED;
  st.progress = 0.5;
  st.measured_wrench = v_.wrench();
  idl::copy_bounded(st.reason, "force lost in a constraining DOF");
  const auto& s = round_trip("skill_status", st);
  EXPECT_EQ(s.command_id, 42u);
  EXPECT_TRUE(s.header == st.header);
  EXPECT_EQ(s.state, st.state);
  EXPECT_EQ(s.progress, 0.5);
  EXPECT_TRUE(s.measured_wrench == st.measured_wrench);
  EXPECT_TRUE(eq(s.reason, st.reason));
}

TEST_F(TypesRoundTrip, PlanOutcomeAndPegPlacement) {
  mitori_skill_PlanOutcome o{};
  idl::copy_bounded(o.task_id, "peg_in_hole");
  o.header = v_.header("");
  o.succeeded = false;
  o.step_count = 6;
  o.steps_succeeded = 3;
  o.has_failed_step = true;
  o.failed_step = 3;
  o.failed_kind = mitori_task_SKILL_SLIDE_TRANSLATION;
  o.duration_s = v_.d();
  idl::copy_bounded(o.reason, "sub-skill 4/6 (slide in translation) failed: pushed back against the motion");
  const auto& a = round_trip("plan_outcome", o);
  EXPECT_TRUE(eq(a.task_id, "peg_in_hole"));
  EXPECT_TRUE(a.header == o.header);
  EXPECT_FALSE(a.succeeded);
  EXPECT_EQ(a.step_count, 6u);
  EXPECT_EQ(a.steps_succeeded, 3u);
  EXPECT_TRUE(a.has_failed_step);
  EXPECT_EQ(a.failed_step, 3u);
  EXPECT_EQ(a.failed_kind, o.failed_kind);
  EXPECT_EQ(a.duration_s, o.duration_s);
  EXPECT_TRUE(eq(a.reason, o.reason));

  mitori_sim_PegPlacement p{};
  idl::copy_bounded(p.world_id, "cell");
  p.header = v_.header("holed_block");
  p.grasped = true;
  p.held = false;
  p.at_bottom = true;
  p.height_above_bottom_m = v_.d();
  p.off_axis_m = v_.d();
  p.tilt_rad = v_.d();
  p.peak_contact_force_n = v_.d();
  p.ended = true;
  const auto& b = round_trip("peg_placement", p);
  EXPECT_TRUE(eq(b.world_id, "cell"));
  EXPECT_TRUE(b.header == p.header);
  EXPECT_TRUE(b.grasped);
  EXPECT_FALSE(b.held);
  EXPECT_TRUE(b.at_bottom);
  EXPECT_EQ(b.height_above_bottom_m, p.height_above_bottom_m);
  EXPECT_EQ(b.off_axis_m, p.off_axis_m);
  EXPECT_EQ(b.tilt_rad, p.tilt_rad);
  EXPECT_EQ(b.peak_contact_force_n, p.peak_contact_force_n);
  EXPECT_TRUE(b.ended);
}

TEST_F(TypesRoundTrip, ArmSetpointAndState) {
  mitori_control_ArmSetpoint sp{};
  sp.arm_id = 7;
  sp.stamp = v_.stamp();
  sp.mode = mitori_control_ARM_CARTESIAN_POSE;
  for (auto& q : sp.joint_position_rad) q = v_.d();
  sp.base_T_tcp = v_.pose();
  sp.valid_until_ns = sp.stamp.stamp_ns + 4'000'000;
  const auto& a = round_trip("arm_setpoint", sp);
  EXPECT_EQ(a.arm_id, 7u);
  EXPECT_TRUE(a.stamp == sp.stamp);
  EXPECT_EQ(a.mode, sp.mode);
  EXPECT_TRUE(same(a.joint_position_rad, sp.joint_position_rad));
  EXPECT_TRUE(a.base_T_tcp == sp.base_T_tcp);
  EXPECT_EQ(a.valid_until_ns, sp.valid_until_ns);

  mitori_control_ArmState st{};
  st.arm_id = 7;
  st.stamp = v_.stamp();
  st.mode = mitori_control_ARM_HOLD;
  for (auto& q : st.joint_position_rad) q = v_.d();
  for (auto& q : st.joint_velocity_rad_s) q = v_.d();
  st.base_T_tcp = v_.pose();
  st.limit_flags = mitori_control_LIMIT_SETPOINT_STALE | mitori_control_LIMIT_WORKSPACE;
  st.last_setpoint_seq = v_.u();
  st.setpoints_rejected = v_.u();
  const auto& s = round_trip("arm_state", st);
  EXPECT_TRUE(s.stamp == st.stamp);
  EXPECT_EQ(s.mode, st.mode);
  EXPECT_TRUE(same(s.joint_position_rad, st.joint_position_rad));
  EXPECT_TRUE(same(s.joint_velocity_rad_s, st.joint_velocity_rad_s));
  EXPECT_TRUE(s.base_T_tcp == st.base_T_tcp);
  EXPECT_EQ(s.limit_flags, st.limit_flags);
  EXPECT_EQ(s.last_setpoint_seq, st.last_setpoint_seq);
  EXPECT_EQ(s.setpoints_rejected, st.setpoints_rejected);
}

TEST_F(TypesRoundTrip, HandSetpointAndState) {
  mitori_control_HandSetpoint sp{};
  sp.hand_id = 0;
  sp.stamp = v_.stamp();
  sp.mode = mitori_control_HAND_GRASP;
  sp.finger_count = 4;
  for (auto& f : sp.fingers)
    for (auto& q : f.joint_position_rad) q = v_.d();
  sp.grasp_force_n = v_.d();
  sp.valid_until_ns = v_.u();
  const auto& a = round_trip("hand_setpoint", sp);
  EXPECT_EQ(a.hand_id, 0u);
  EXPECT_TRUE(a.stamp == sp.stamp);
  EXPECT_EQ(a.mode, sp.mode);
  EXPECT_EQ(a.finger_count, 4);
  EXPECT_TRUE(same(a.fingers, sp.fingers));
  EXPECT_EQ(a.grasp_force_n, sp.grasp_force_n);
  EXPECT_EQ(a.valid_until_ns, sp.valid_until_ns);

  mitori_control_HandState st{};
  st.hand_id = 1;
  st.stamp = v_.stamp();
  st.mode = mitori_control_HAND_POSITION;
  st.finger_count = 3;
  for (auto& f : st.fingers) {
    for (auto& q : f.joint_position_rad) q = v_.d();
    f.fingertip_wrench = v_.wrench();
    f.in_contact = true;
  }
  st.limit_flags = mitori_control_LIMIT_JOINT_POSITION;
  st.last_setpoint_seq = v_.u();
  st.setpoints_rejected = v_.u();
  const auto& s = round_trip("hand_state", st);
  EXPECT_EQ(s.hand_id, 1u);
  EXPECT_TRUE(s.stamp == st.stamp);
  EXPECT_EQ(s.finger_count, 3);
  EXPECT_TRUE(same(s.fingers, st.fingers));
  EXPECT_EQ(s.limit_flags, st.limit_flags);
  EXPECT_EQ(s.last_setpoint_seq, st.last_setpoint_seq);
  EXPECT_EQ(s.setpoints_rejected, st.setpoints_rejected);
}

TEST_F(TypesRoundTrip, HealthAndStreamStats) {
  mitori_system_Health h{};
  idl::copy_bounded(h.service, "perception");
  h.header = v_.header("");
  idl::copy_bounded(h.host, "vision-pc");
  h.pid = 4242;
  h.state = mitori_system_SERVICE_DEGRADED;
  h.uptime_ms = v_.u();
  idl::copy_bounded(h.detail, "12 frames rejected: wrong size");
  const auto& a = round_trip("health", h);
  EXPECT_TRUE(eq(a.service, "perception"));
  EXPECT_TRUE(a.header == h.header);
  EXPECT_TRUE(eq(a.host, "vision-pc"));
  EXPECT_EQ(a.pid, 4242);
  EXPECT_EQ(a.state, h.state);
  EXPECT_EQ(a.uptime_ms, h.uptime_ms);
  EXPECT_TRUE(eq(a.detail, h.detail));

  mitori_system_StreamStats s{};
  idl::copy_bounded(s.service, "frame_monitor");
  idl::copy_bounded(s.topic, "depth_frames");
  s.header = v_.header("");
  s.window_s = v_.d();
  s.rate_hz = v_.d();
  s.period_min_ms = v_.d();
  s.period_max_ms = v_.d();
  s.period_std_ms = v_.d();
  s.latency_mean_ms = v_.d();
  s.latency_max_ms = v_.d();
  s.bandwidth_mbps = v_.d();
  s.received = v_.u();
  s.lost = v_.u();
  s.rejected = v_.u();
  idl::copy_bounded(s.last_rejection, "zero intrinsics");
  const auto& b = round_trip("stream_stats", s);
  EXPECT_TRUE(eq(b.service, "frame_monitor"));
  EXPECT_TRUE(eq(b.topic, "depth_frames"));
  EXPECT_TRUE(b.header == s.header);
  EXPECT_EQ(std::memcmp(&b.window_s, &s.window_s, sizeof(double) * 8), 0);
  EXPECT_EQ(b.received, s.received);
  EXPECT_EQ(b.lost, s.lost);
  EXPECT_EQ(b.rejected, s.rejected);
  EXPECT_TRUE(eq(b.last_rejection, s.last_rejection));
}

TEST_F(TypesRoundTrip, BenchPayload) {
  std::vector<uint8_t> data(64 * 1024);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 7);
  mitori_bench_Payload in{};
  in.key = 3;
  in.seq = 99;
  in.stamp_ns = 12345;
  idl::borrow_sequence(in.data, std::span<uint8_t>(data));
  const auto& out = round_trip("bench_stream", in);
  EXPECT_EQ(out.key, 3u);
  EXPECT_EQ(out.seq, 99u);
  EXPECT_EQ(out.stamp_ns, 12345);
  ASSERT_EQ(out.data._length, data.size());
  EXPECT_TRUE(std::equal(data.begin(), data.end(), out.data._buffer));
}

TEST(DataModel, DescriptorsAreFinalXcdr1AndControlTypesFixedSize) {
  for (const auto* d : idl::kAllTopicDescriptors) {
    EXPECT_EQ(std::string_view(d->m_typename).substr(0, 8), "mitori::") << d->m_typename;
    // XCDR1 for other vendors' tools: an appendable or mutable type would start with a
    // DLC or PLC op and be written as XCDR2.
    const uint32_t first_op = d->m_ops[0] & 0xff000000u;
    EXPECT_NE(first_op, DDS_OP_DLC) << d->m_typename;
    EXPECT_NE(first_op, DDS_OP_PLC) << d->m_typename;
  }
  for (const auto* d : {&mitori_control_ArmSetpoint_desc, &mitori_control_ArmState_desc,
                        &mitori_control_HandSetpoint_desc, &mitori_control_HandState_desc}) {
    EXPECT_NE(d->m_flagset & DDS_TOPIC_FIXED_SIZE, 0u) << d->m_typename;
  }
}

}  // namespace
}  // namespace mitori
