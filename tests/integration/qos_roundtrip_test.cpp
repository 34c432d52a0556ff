// Every policy of the table survives the whole way a recorded writer's QoS goes: from a profile
// in YAML to the DDS writer, back out of DDS (dds_get_qos and discovery, which the recorder
// reads), into the MCAP channel metadata, and onto the writer `mitori play` creates.
#include <gtest/gtest.h>

#include "mitori/mesh/discovery.hpp"
#include "mitori/mesh/mesh.hpp"
#include "mitori/qos/policy_table.hpp"
#include "recorded_qos.hpp"
#include "support/every_policy.hpp"
#include "support/test_env.hpp"

namespace mitori {
namespace {

using namespace std::chrono_literals;
using testing::kEveryPolicyProfile;
using testing::test_domain;

TEST(QosRoundTrip, EveryPolicyGoesFromYamlThroughDdsAndTheRecordingToTheReplayedWriter) {
  auto config = qos::QosConfig::load_default();
  config.profiles.apply_overrides_text(testing::kEveryPolicyYaml, "every_policy.yaml");
  const qos::Policies want = config.profiles.resolve(kEveryPolicyProfile, qos::Role::kWriter);
  const mesh::Participant pp(test_domain(), config);
  const mesh::Writer<mitori_bench_Payload> writer(pp, "bench_stream", mesh::EndpointOptions{kEveryPolicyProfile});

  const qos::Policies applied = mesh::entity_policies(writer.handle(), qos::Role::kWriter);
  mesh::Discovery discovery(pp);
  ASSERT_TRUE(
      discovery.wait_for([](const mesh::Discovery& d) { return !d.writers("bench_stream", true).empty(); }, 5s));
  const qos::Policies discovered = discovery.writers("bench_stream", true).front().policies;
  const auto blobs = mesh::DynamicType::blobs_of(idl::TopicType<mitori_bench_Payload>::descriptor());
  const auto recorded = tools::read_channel_metadata("bench_stream", tools::channel_metadata(discovered, {}, blobs));
  const mesh::RawWriter replayed_writer(
      pp, blobs, "bench_stream_replayed",
      mesh::make_qos(tools::replay_writer_policies(recorded.policies), qos::Role::kWriter));
  const qos::Policies replayed = mesh::entity_policies(replayed_writer.handle(), qos::Role::kWriter);

  const qos::Policies defaults = qos::default_policies(qos::Role::kWriter);
  const qos::Policies want_replayed = tools::replay_writer_policies(want);
  for (const auto& policy : qos::kPolicies) {
    const auto text = [&](const qos::Policies& p) { return qos::policy_text(policy.id, p); };
    EXPECT_FALSE(qos::same_policy(policy.id, want, defaults))
        << policy.key << " keeps its default in " << kEveryPolicyProfile << ", so this test proves nothing for it";
    EXPECT_TRUE(qos::same_policy(policy.id, applied, want))
        << policy.key << ": DDS applied " << text(applied) << ", the profile says " << text(want);
    EXPECT_TRUE(qos::same_policy(policy.id, discovered, want))
        << policy.key << ": discovery says " << text(discovered) << ", the profile " << text(want);
    EXPECT_TRUE(qos::same_policy(policy.id, recorded.policies, want))
        << policy.key << ": the recording restores " << text(recorded.policies) << ", the writer had " << text(want);
    EXPECT_TRUE(qos::same_policy(policy.id, replayed, want_replayed))
        << policy.key << ": the replayed writer has " << text(replayed) << ", expected " << text(want_replayed);
  }
}

}  // namespace
}  // namespace mitori
