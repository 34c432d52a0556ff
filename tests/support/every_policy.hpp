// A profile that sets every policy of the table to a value other than its writer default, for
// tests that follow each policy from YAML to wherever it goes. A test that uses it also checks
// that each policy really differs from the default, so a policy added to the table without a
// value here fails instead of passing on defaults.
#pragma once

namespace mitori::testing {

inline constexpr const char* kEveryPolicyProfile = "every_policy";
inline constexpr const char* kEveryPolicyYaml = R"(
profiles:
  every_policy:
    reliability: {kind: reliable, max_blocking_time: 250ms}
    history: {kind: keep_last, depth: 5}
    durability: transient_local
    deadline: 1500ms
    latency_budget: 3ms
    liveliness: {kind: manual_by_topic, lease_duration: 2s}
    ownership: exclusive
    resource_limits: {max_samples: 100, max_instances: 10, max_samples_per_instance: 10}
    destination_order: by_source_timestamp
    writer:
      durability_service:
        service_cleanup_delay: 2s
        history: {kind: keep_last, depth: 3}
        resource_limits: {max_samples: 50, max_instances: 5, max_samples_per_instance: 10}
      lifespan: 250us
      ownership_strength: 7
      transport_priority: 3
      autodispose_unregistered_instances: false
)";

}  // namespace mitori::testing
