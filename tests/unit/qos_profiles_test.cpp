#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/qos/catalogue.hpp"
#include "mitori/qos/policy_table.hpp"
#include "mitori/qos/profiles.hpp"
#include "support/every_policy.hpp"

namespace mitori::qos {
namespace {

using namespace std::chrono_literals;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Expects parsing to fail with a message naming every one of `parts`.
template <class Fn>
void expect_config_error(Fn&& fn, std::initializer_list<std::string> parts) {
  try {
    fn();
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    for (const auto& p : parts) EXPECT_THAT(e.what(), HasSubstr(p)) << "in: " << e.what();
  }
}

ProfileSet parse(const std::string& text) { return ProfileSet::parse(text, "test.yaml"); }

TEST(QosProfiles, ShippedProfilesLoad) {
  const ProfileSet set = ProfileSet::load(default_qos_dir() / "profiles.yaml");
  for (const char* name : {"sensor_stream", "state_stream", "latched_state", "command_event", "control_stream",
                           "control_command", "health"}) {
    EXPECT_TRUE(set.contains(name)) << name;
  }
}

TEST(QosProfiles, ParsesEveryPolicyForm) {
  const ProfileSet set = parse(R"(
profiles:
  p:
    reliability: {kind: reliable, max_blocking_time: 250ms}
    history: {kind: keep_last, depth: 7}
    durability: transient_local
    durability_service: {history: {kind: keep_last, depth: 3}, service_cleanup_delay: 1s}
    deadline: 1.5s
    latency_budget: 0
    liveliness: {kind: manual_by_topic, lease_duration: 20ms}
    ownership: exclusive
    resource_limits: {max_samples: 100, max_instances: 10, max_samples_per_instance: 10}
    destination_order: by_source_timestamp
    writer:
      lifespan: 250us
      ownership_strength: 5
      transport_priority: 1
      autodispose_unregistered_instances: false
)");
  const Policies& w = set.resolve("p", Role::kWriter);
  EXPECT_EQ(w.reliability, Reliability::kReliable);
  EXPECT_EQ(w.max_blocking_time, 250ms);
  EXPECT_EQ(w.history, (History{HistoryKind::kKeepLast, 7}));
  EXPECT_EQ(w.durability, Durability::kTransientLocal);
  EXPECT_EQ(w.durability_service.history.depth, 3);
  EXPECT_EQ(w.durability_service.service_cleanup_delay, 1s);
  EXPECT_EQ(w.deadline, 1500ms);
  EXPECT_EQ(w.latency_budget, 0ns);
  EXPECT_EQ(w.liveliness, Liveliness::kManualByTopic);
  EXPECT_EQ(w.lease_duration, 20ms);
  EXPECT_EQ(w.ownership, Ownership::kExclusive);
  EXPECT_EQ(w.resource_limits, (ResourceLimits{100, 10, 10}));
  EXPECT_EQ(w.destination_order, DestinationOrder::kBySourceTimestamp);
  EXPECT_EQ(w.lifespan, 250us);
  EXPECT_EQ(w.ownership_strength, 5);
  EXPECT_EQ(w.transport_priority, 1);
  EXPECT_FALSE(w.autodispose_unregistered_instances);

  // Writer-only policies do not leak into the reader.
  const Policies& r = set.resolve("p", Role::kReader);
  EXPECT_EQ(r.lifespan, kInfinite);
  EXPECT_EQ(r.ownership_strength, 0);
  EXPECT_EQ(r.transport_priority, 0);
  EXPECT_EQ(r.history, w.history);
}

TEST(QosProfiles, UnsetPoliciesAreDdsDefaultsPerRole) {
  const ProfileSet set = parse("profiles:\n  empty: {}\n");
  EXPECT_EQ(set.resolve("empty", Role::kWriter), default_policies(Role::kWriter));
  EXPECT_EQ(set.resolve("empty", Role::kReader), default_policies(Role::kReader));
  EXPECT_EQ(set.resolve("empty", Role::kWriter).reliability, Reliability::kReliable);
  EXPECT_EQ(set.resolve("empty", Role::kReader).reliability, Reliability::kBestEffort);
}

TEST(QosProfiles, RoleSectionsOverrideTheSharedOnes) {
  const ProfileSet set = parse(R"(
profiles:
  p:
    deadline: 6ms
    writer: {deadline: 4ms}
)");
  EXPECT_EQ(set.resolve("p", Role::kWriter).deadline, 4ms);
  EXPECT_EQ(set.resolve("p", Role::kReader).deadline, 6ms);
}

TEST(QosProfiles, BaseIsAppliedFirstAndChains) {
  const ProfileSet set = parse(R"(
profiles:
  a: {reliability: reliable, deadline: 1s, history: {kind: keep_last, depth: 4}}
  b: {base: a, deadline: 2s}
  c: {base: b, ownership: exclusive}
)");
  const Policies& c = set.resolve("c", Role::kReader);
  EXPECT_EQ(c.reliability, Reliability::kReliable);
  EXPECT_EQ(c.deadline, 2s);
  EXPECT_EQ(c.history.depth, 4);
  EXPECT_EQ(c.ownership, Ownership::kExclusive);
}

TEST(QosProfiles, OverridesChangeFieldsAndAddProfiles) {
  ProfileSet set = parse(R"(
profiles:
  p: {reliability: reliable, history: {kind: keep_last, depth: 4}, deadline: 1s}
  child: {base: p}
)");
  set.apply_overrides_text(R"(
profiles:
  p: {deadline: 3s}
  extra: {reliability: best_effort}
)",
                           "site.yaml");
  const Policies& p = set.resolve("p", Role::kReader);
  EXPECT_EQ(p.deadline, 3s);
  EXPECT_EQ(p.history.depth, 4);                                // untouched fields stay
  EXPECT_EQ(set.resolve("child", Role::kReader).deadline, 3s);  // inheritors see the change
  EXPECT_TRUE(set.contains("extra"));
}

TEST(QosProfiles, AnOverrideOfOneLimitKeepsTheOthers) {
  ProfileSet set = parse(R"(
profiles:
  p:
    history: keep_all
    resource_limits: {max_samples: 256, max_instances: 8, max_samples_per_instance: 64}
    durability_service: {history: {kind: keep_last, depth: 3}, resource_limits: {max_samples: 30}}
)");
  set.apply_overrides_text(
      "profiles:\n  p:\n    resource_limits: {max_samples: 512}\n"
      "    durability_service: {service_cleanup_delay: 1s}\n",
      "site.yaml");
  const Policies& w = set.resolve("p", Role::kWriter);
  EXPECT_EQ(w.resource_limits, (ResourceLimits{512, 8, 64}));
  EXPECT_EQ(w.durability_service.history.depth, 3);
  EXPECT_EQ(w.durability_service.resource_limits.max_samples, 30);
  EXPECT_EQ(w.durability_service.service_cleanup_delay, 1s);
}

TEST(QosProfiles, DurabilityServiceIsAWriterPolicy) {
  const ProfileSet set = parse(
      "profiles:\n  p:\n    durability: transient_local\n"
      "    durability_service: {history: {kind: keep_last, depth: 4}}\n");
  EXPECT_EQ(set.resolve("p", Role::kWriter).durability_service.history.depth, 4);
  EXPECT_EQ(set.resolve("p", Role::kReader).durability_service, default_policies(Role::kReader).durability_service);
  expect_config_error([] { parse("profiles:\n  p:\n    reader: {durability_service: {}}\n"); },
                      {"reader.durability_service", "writer policy"});
  expect_config_error(
      [] {
        parse(
            "profiles:\n  p:\n    durability_service: {history: {kind: keep_last, depth: 9},"
            " resource_limits: {max_samples_per_instance: 2}}\n");
      },
      {"durability_service.history.depth 9", "max_samples_per_instance 2"});
}

TEST(QosProfiles, UnknownProfileIsAnErrorNamingKnownOnes) {
  const ProfileSet set = parse("profiles:\n  known: {}\n");
  expect_config_error([&] { set.resolve("nope", Role::kWriter); }, {"nope", "known"});
}

TEST(QosProfiles, UnknownPolicyNamesFileLineProfileAndField) {
  expect_config_error([] { parse("profiles:\n  p:\n    relability: reliable\n"); },
                      {"test.yaml:3", "profile 'p'", "field 'relability'", "unknown policy"});
}

TEST(QosProfiles, UnknownNestedFieldIsAnError) {
  expect_config_error([] { parse("profiles:\n  p:\n    history: {kind: keep_last, deep: 3}\n"); },
                      {"profile 'p'", "field 'history.deep'", "unknown field"});
}

TEST(QosProfiles, WrongEnumValueListsTheChoices) {
  expect_config_error([] { parse("profiles:\n  p:\n    reliability: sometimes\n"); },
                      {"field 'reliability'", "value 'sometimes'", "best_effort", "reliable"});
}

TEST(QosProfiles, BadDurationIsAnError) {
  expect_config_error([] { parse("profiles:\n  p:\n    deadline: soon\n"); },
                      {"field 'deadline'", "value 'soon'", "duration"});
  expect_config_error([] { parse("profiles:\n  p:\n    deadline: 15\n"); }, {"field 'deadline'", "value '15'", "unit"});
  expect_config_error([] { parse("profiles:\n  p:\n    deadline: -5ms\n"); }, {"field 'deadline'", "value '-5ms'"});
}

TEST(QosProfiles, NonPositiveDepthIsAnError) {
  expect_config_error([] { parse("profiles:\n  p:\n    history: {kind: keep_last, depth: 0}\n"); },
                      {"field 'history.depth'", "value '0'", "between 1"});
  expect_config_error([] { parse("profiles:\n  p:\n    history: {kind: keep_last, depth: many}\n"); },
                      {"field 'history.depth'", "value 'many'", "integer"});
}

TEST(QosProfiles, KeepAllWithDepthIsAnError) {
  expect_config_error([] { parse("profiles:\n  p:\n    history: {kind: keep_all, depth: 3}\n"); },
                      {"history.depth", "keep_all has no depth"});
}

TEST(QosProfiles, TransientDurabilityIsRefusedWithTheReason) {
  expect_config_error([] { parse("profiles:\n  p:\n    durability: transient\n"); },
                      {"field 'durability'", "value 'transient'", "transient_local"});
}

TEST(QosProfiles, WriterPolicyInReaderSectionIsAnError) {
  expect_config_error([] { parse("profiles:\n  p:\n    reader: {lifespan: 1s}\n"); },
                      {"field 'reader.lifespan'", "writer policy"});
}

TEST(QosProfiles, DepthAboveResourceLimitIsAnError) {
  expect_config_error(
      [] {
        parse(R"(
profiles:
  p:
    history: {kind: keep_last, depth: 10}
    resource_limits: {max_samples_per_instance: 5}
)");
      },
      {"profile 'p'", "history.depth 10", "max_samples_per_instance 5"});
}

TEST(QosProfiles, ManualLivelinessWithoutLeaseIsAnError) {
  expect_config_error([] { parse("profiles:\n  p:\n    liveliness: manual_by_topic\n"); },
                      {"profile 'p'", "lease_duration"});
}

TEST(QosProfiles, UnknownBaseAndCyclesAreErrors) {
  expect_config_error([] { parse("profiles:\n  p: {base: ghost}\n"); },
                      {"profile 'p'", "field 'base'", "ghost", "no such profile"});
  expect_config_error([] { parse("profiles:\n  a: {base: b}\n  b: {base: a}\n"); }, {"inheritance cycle"});
}

TEST(QosProfiles, DuplicateProfileIsAnError) {
  expect_config_error([] { parse("profiles:\n  p: {}\n  p: {}\n"); }, {"profile 'p'", "twice"});
}

TEST(QosProfiles, SyntaxErrorNamesFileAndLine) {
  expect_config_error([] { parse("profiles:\n  p: {reliability: [\n"); }, {"test.yaml:", "not valid YAML"});
}

TEST(QosProfiles, MissingFileIsAnError) {
  expect_config_error([] { ProfileSet::load("/nonexistent/profiles.yaml"); },
                      {"/nonexistent/profiles.yaml", "cannot open"});
}

TEST(QosProfiles, UnknownTopLevelEntryIsAnError) {
  expect_config_error([] { parse("profile:\n  p: {}\n"); }, {"field 'profile'", "unknown"});
}

TEST(QosProfiles, OverrideErrorsNameTheOverrideFile) {
  ProfileSet set = parse("profiles:\n  p: {}\n");
  try {
    set.apply_overrides_text("profiles:\n  p: {deadline: never}\n", "site.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("site.yaml:2"), HasSubstr("deadline"), HasSubstr("never")));
  }
}

TEST(QosProfiles, CompatibilityFollowsRequestedOffered) {
  Policies w = default_policies(Role::kWriter);
  Policies r = default_policies(Role::kReader);
  EXPECT_TRUE(incompatibilities(w, r).empty());

  w.reliability = Reliability::kBestEffort;
  r.reliability = Reliability::kReliable;
  r.durability = Durability::kTransientLocal;
  w.deadline = 10ms;
  r.deadline = 5ms;
  w.ownership = Ownership::kExclusive;
  const auto bad = incompatibilities(w, r);
  std::vector<std::string> names;
  for (const auto& i : bad) names.push_back(i.policy);
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("reliability", "durability", "deadline", "ownership"));
}

TEST(QosPolicyTable, EveryPolicyReadsBackFromItsText) {
  const Policies set =
      parse(::mitori::testing::kEveryPolicyYaml).resolve(::mitori::testing::kEveryPolicyProfile, Role::kWriter);
  const Policies defaults = default_policies(Role::kWriter);
  for (const auto& policy : kPolicies) {
    EXPECT_FALSE(same_policy(policy.id, set, defaults)) << policy.key << " is not set by the test profile";
    Policies back = defaults;
    set_policy_from_text(policy.id, policy_text(policy.id, set), "test", back);
    EXPECT_TRUE(same_policy(policy.id, back, set))
        << policy.key << ": " << policy_text(policy.id, set) << " read back as " << policy_text(policy.id, back);
  }
}

TEST(QosPolicyTable, WriterPoliciesAreRefusedInTheReaderSectionAndDefaultOnReaders) {
  const ProfileSet set = parse(::mitori::testing::kEveryPolicyYaml);
  const Policies reader_defaults = default_policies(Role::kReader);
  for (const auto& policy : kPolicies) {
    if (!policy.writer_only) continue;
    const std::string key(policy.key);
    EXPECT_TRUE(
        same_policy(policy.id, set.resolve(::mitori::testing::kEveryPolicyProfile, Role::kReader), reader_defaults))
        << key;
    expect_config_error([&] { parse("profiles:\n  p:\n    reader: {" + key + ": 1}\n"); },
                        {"reader." + key, "writer policy"});
  }
}

TEST(QosPolicyTable, RecordedTextKeepsWhatAProfileRefuses) {
  Policies p = default_policies(Role::kWriter);
  set_policy_from_text(PolicyId::kDurability, "transient", "recording", p);
  EXPECT_EQ(p.durability, Durability::kTransient);
}

TEST(QosPolicyTable, WholeNanosecondsAreExact) {
  const Policies p = parse("profiles:\n  p: {deadline: 123456789012345678ns}\n").resolve("p", Role::kWriter);
  EXPECT_EQ(p.deadline.count(), 123456789012345678);
}

}  // namespace
}  // namespace mitori::qos
