// The QoS Cyclone actually applied to created entities, read back with dds_get_qos, equals
// the profile: nothing is lost or changed between the YAML file and the wire.
#include <gtest/gtest.h>

#include "mitori/mesh/mesh.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using testing::shipped_qos;
using testing::test_domain;

class QosReadback : public ::testing::TestWithParam<std::string> {};

TEST_P(QosReadback, EntityQosEqualsProfile) {
  const std::string profile = GetParam();
  const mesh::Participant pp(test_domain(), shipped_qos());
  const mesh::EndpointOptions opt{profile};
  const mesh::Writer<mitori_bench_Payload> w(pp, "bench_stream", opt);
  const mesh::Reader<mitori_bench_Payload> r(pp, "bench_stream", opt);

  const auto& want_w = shipped_qos().profiles.resolve(profile, qos::Role::kWriter);
  const auto& want_r = shipped_qos().profiles.resolve(profile, qos::Role::kReader);
  const auto got_w = mesh::entity_policies(w.handle(), qos::Role::kWriter);
  const auto got_r = mesh::entity_policies(r.handle(), qos::Role::kReader);
  EXPECT_EQ(got_w, want_w) << "writer applied:\n" << qos::describe(got_w) << "profile:\n" << qos::describe(want_w);
  EXPECT_EQ(got_r, want_r) << "reader applied:\n" << qos::describe(got_r) << "profile:\n" << qos::describe(want_r);
}

INSTANTIATE_TEST_SUITE_P(EveryProfile, QosReadback, ::testing::ValuesIn(shipped_qos().profiles.names()),
                         [](const auto& p) { return p.param; });

TEST(QosReadbackCatalogue, EveryCatalogueTopicGetsItsProfile) {
  const mesh::Participant pp(test_domain(), shipped_qos());
  const auto& topics = shipped_qos().catalogue;
  const auto check = [&](const auto& writer, const auto& reader, const std::string& topic) {
    const auto& profile = topics.topic(topic).profile;
    EXPECT_EQ(mesh::entity_policies(writer.handle(), qos::Role::kWriter),
              shipped_qos().profiles.resolve(profile, qos::Role::kWriter))
        << topic;
    EXPECT_EQ(mesh::entity_policies(reader.handle(), qos::Role::kReader),
              shipped_qos().profiles.resolve(profile, qos::Role::kReader))
        << topic;
  };
  check(mesh::Writer<mitori_sensing_DepthFrame>(pp, "depth_frames"),
        mesh::Reader<mitori_sensing_DepthFrame>(pp, "depth_frames"), "depth_frames");
  check(mesh::Writer<mitori_control_ArmSetpoint>(pp, "arm_setpoint"),
        mesh::Reader<mitori_control_ArmSetpoint>(pp, "arm_setpoint"), "arm_setpoint");
  check(mesh::Writer<mitori_skill_SubSkillCommand>(pp, "skill_command"),
        mesh::Reader<mitori_skill_SubSkillCommand>(pp, "skill_command"), "skill_command");
  check(mesh::Writer<mitori_task_TaskModel>(pp, "task_model"), mesh::Reader<mitori_task_TaskModel>(pp, "task_model"),
        "task_model");
  check(mesh::Writer<mitori_system_Health>(pp, "health"), mesh::Reader<mitori_system_Health>(pp, "health"), "health");
}

TEST(QosReadbackOverrides, AnOverrideFileReachesTheEntity) {
  auto config = qos::QosConfig::load_default();
  config.profiles.apply_overrides_text("profiles:\n  control_command:\n    writer: {ownership_strength: 42}\n",
                                       "site.yaml");
  const mesh::Participant pp(test_domain(), config);
  const mesh::Writer<mitori_control_ArmSetpoint> w(pp, "arm_setpoint");
  EXPECT_EQ(mesh::entity_policies(w.handle(), qos::Role::kWriter).ownership_strength, 42);
}

}  // namespace
}  // namespace mitori
