// The one list of the QoS policies mitori sets. Profile parsing, the compatibility check, the
// dump, the mesh's translation to and from dds_qos_t, the recorder's metadata and `deploy
// verify` all iterate it, so a policy added here (and given its DDS set/get in
// libs/mesh/src/qos.cpp, which checks it has one for every entry) reaches all of them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "mitori/qos/policies.hpp"

namespace mitori::qos {

enum class PolicyId : uint8_t {
  kReliability,
  kHistory,
  kDurability,
  kDurabilityService,
  kDeadline,
  kLatencyBudget,
  kLifespan,
  kLiveliness,
  kOwnership,
  kOwnershipStrength,
  kResourceLimits,
  kTransportPriority,
  kDestinationOrder,
  kWriterDataLifecycle,
};

struct PolicyInfo {
  PolicyId id;
  std::string_view key;  // in profile files and in recordings
  // Cyclone applies it to writers only (durability_service is not in its reader QoS mask).
  bool writer_only;
  // A remote writer's discovery data carries it (the DDS PublicationBuiltinTopicData), so a
  // probe can compare it with the profile.
  bool advertised;
};

inline constexpr std::array<PolicyInfo, 14> kPolicies{{
    {PolicyId::kReliability, "reliability", false, true},
    {PolicyId::kHistory, "history", false, false},
    {PolicyId::kDurability, "durability", false, true},
    {PolicyId::kDurabilityService, "durability_service", true, true},
    {PolicyId::kDeadline, "deadline", false, true},
    {PolicyId::kLatencyBudget, "latency_budget", false, true},
    {PolicyId::kLifespan, "lifespan", true, true},
    {PolicyId::kLiveliness, "liveliness", false, true},
    {PolicyId::kOwnership, "ownership", false, true},
    {PolicyId::kOwnershipStrength, "ownership_strength", true, true},
    {PolicyId::kResourceLimits, "resource_limits", false, false},
    {PolicyId::kTransportPriority, "transport_priority", true, false},
    {PolicyId::kDestinationOrder, "destination_order", false, true},
    {PolicyId::kWriterDataLifecycle, "autodispose_unregistered_instances", true, false},
}};

// Tables indexed by PolicyId (the mesh's DDS translation) rely on this order.
inline constexpr bool policies_in_id_order() {
  for (size_t i = 0; i < kPolicies.size(); ++i)
    if (static_cast<size_t>(kPolicies[i].id) != i) return false;
  return true;
}
static_assert(policies_in_id_order());

constexpr const PolicyInfo& policy_info(PolicyId id) { return kPolicies[static_cast<size_t>(id)]; }

constexpr bool applies_to(const PolicyInfo& info, Role role) { return role == Role::kWriter || !info.writer_only; }

// One policy of `p` in the profile syntax (a YAML scalar or flow map), complete: reading it
// back with set_policy_from_text gives the same value.
std::string policy_text(PolicyId id, const Policies& p);

// Sets one policy of `p` from text in the profile syntax (as a recording keeps it). Throws
// ConfigError naming `source`, the policy and the value.
void set_policy_from_text(PolicyId id, const std::string& text, const std::string& source, Policies& p);

bool same_policy(PolicyId id, const Policies& a, const Policies& b);
void copy_policy(PolicyId id, const Policies& from, Policies& to);

}  // namespace mitori::qos
