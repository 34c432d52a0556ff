// Discovery and the QoS a tool's reader picks to match what it found.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/mesh/discovery.hpp"
#include "mitori/mesh/dynamic.hpp"
#include "mitori/mesh/mesh.hpp"
#include "support/test_env.hpp"

namespace mitori::mesh {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using testing::shipped_qos;
using testing::test_domain;

EndpointInfo writer_with(qos::Reliability r, qos::Durability d, std::vector<std::string> partitions = {}) {
  EndpointInfo e;
  e.side = Side::kWriter;
  e.policies = qos::default_policies(qos::Role::kWriter);
  e.policies.reliability = r;
  e.policies.durability = d;
  e.partitions = std::move(partitions);
  return e;
}

TEST(ReaderQosMatching, TakesWhatEveryWriterOffersAndKeepsAll) {
  auto a = writer_with(qos::Reliability::kReliable, qos::Durability::kTransientLocal);
  auto b = writer_with(qos::Reliability::kReliable, qos::Durability::kTransientLocal);
  a.policies.deadline = 10ms;
  b.policies.deadline = 30ms;
  b.policies.lease_duration = 1s;
  const auto m = reader_qos_matching({a, b});
  EXPECT_EQ(m.policies.reliability, qos::Reliability::kReliable);
  EXPECT_EQ(m.policies.durability, qos::Durability::kTransientLocal);
  EXPECT_EQ(m.policies.history.kind, qos::HistoryKind::kKeepAll);
  EXPECT_EQ(m.policies.deadline, 30ms);  // no stricter than the loosest writer
  EXPECT_EQ(m.policies.lease_duration, qos::kInfinite);
  EXPECT_TRUE(m.downgrades.empty());
  for (const auto& w : {a, b}) EXPECT_TRUE(qos::incompatibilities(w.policies, m.policies).empty());
}

TEST(ReaderQosMatching, SaysWhatItGivesUpWhenWritersDisagree) {
  const auto m = reader_qos_matching({writer_with(qos::Reliability::kReliable, qos::Durability::kTransientLocal),
                                      writer_with(qos::Reliability::kBestEffort, qos::Durability::kVolatile)});
  EXPECT_EQ(m.policies.reliability, qos::Reliability::kBestEffort);
  EXPECT_EQ(m.policies.durability, qos::Durability::kVolatile);
  ASSERT_EQ(m.downgrades.size(), 2u);
  EXPECT_THAT(m.downgrades[0], HasSubstr("reliability"));
  EXPECT_THAT(m.downgrades[1], HasSubstr("durability"));
}

TEST(ReaderQosMatching, JoinsTheWritersPartitionsIncludingTheDefaultOne) {
  const auto m = reader_qos_matching({writer_with(qos::Reliability::kReliable, qos::Durability::kVolatile, {"lab"}),
                                      writer_with(qos::Reliability::kReliable, qos::Durability::kVolatile, {})});
  EXPECT_EQ(m.partitions, (std::vector<std::string>{"", "lab"}));
  EXPECT_EQ(read_partitions(m.qos.get()), m.partitions);
}

TEST(Discovery, SeesAnotherParticipantsWriterWithItsQosAndType) {
  Participant publisher(test_domain(), shipped_qos());
  Participant tool(test_domain(), shipped_qos());
  Writer<mitori_perception_ObjectPose> writer(publisher, "object_poses");
  Discovery discovery(tool);
  ASSERT_TRUE(discovery.wait_for([](const Discovery& d) { return !d.writers("object_poses").empty(); }, 5s));
  const auto found = discovery.writers("object_poses");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].type_name, "mitori::perception::ObjectPose");
  EXPECT_EQ(found[0].policies, entity_policies(writer.handle(), qos::Role::kWriter));
  // A writer of the same process shows no type information in 0.10.2's built-in topics (a
  // remote one does: the system tests resolve those); the writer's own stands in here.
  dds_typeinfo_t* info = nullptr;
  ASSERT_EQ(dds_get_typeinfo(writer.handle(), &info), DDS_RETCODE_OK);
  const auto* who = discovery.participant(found[0].participant_key);
  ASSERT_NE(who, nullptr);
  EXPECT_NE(who->pid, "?");
  // The tool's own endpoints are left out unless asked for.
  EXPECT_TRUE(std::find(discovery.topics().begin(), discovery.topics().end(), "object_poses") !=
              discovery.topics().end());

  const auto type = DynamicType::resolve(tool, info, 5s);
  dds_free_typeinfo(info);
  EXPECT_EQ(type->name(), "mitori::perception::ObjectPose");
  EXPECT_TRUE(type->blobs().keyed);
  EXPECT_FALSE(type->blobs().type_mapping.empty());
  ASSERT_NE(dyn::find_member(*type->type(), "header"), nullptr);
}

}  // namespace
}  // namespace mitori::mesh
