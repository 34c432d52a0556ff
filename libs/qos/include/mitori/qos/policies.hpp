// The QoS policies mitori sets, as plain values with no DDS dependency, so profile files can be
// loaded, validated and checked for writer/reader compatibility without a DDS runtime.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mitori::qos {

using Duration = std::chrono::nanoseconds;
inline constexpr Duration kInfinite = Duration::max();
inline constexpr int32_t kUnlimited = -1;

enum class Role { kWriter, kReader };
enum class Reliability { kBestEffort, kReliable };
enum class HistoryKind { kKeepLast, kKeepAll };
enum class Durability { kVolatile, kTransientLocal, kTransient, kPersistent };
enum class Liveliness { kAutomatic, kManualByParticipant, kManualByTopic };
enum class Ownership { kShared, kExclusive };
enum class DestinationOrder { kByReceptionTimestamp, kBySourceTimestamp };

// The names of an enum's values in profile files, recordings and messages, weakest first.
template <class E>
struct EnumName {
  std::string_view name;
  E value;
};
inline constexpr EnumName<Reliability> kReliabilityNames[] = {{"best_effort", Reliability::kBestEffort},
                                                              {"reliable", Reliability::kReliable}};
inline constexpr EnumName<HistoryKind> kHistoryKindNames[] = {{"keep_last", HistoryKind::kKeepLast},
                                                              {"keep_all", HistoryKind::kKeepAll}};
inline constexpr EnumName<Durability> kDurabilityNames[] = {{"volatile", Durability::kVolatile},
                                                            {"transient_local", Durability::kTransientLocal},
                                                            {"transient", Durability::kTransient},
                                                            {"persistent", Durability::kPersistent}};
inline constexpr EnumName<Liveliness> kLivelinessNames[] = {{"automatic", Liveliness::kAutomatic},
                                                            {"manual_by_participant", Liveliness::kManualByParticipant},
                                                            {"manual_by_topic", Liveliness::kManualByTopic}};
inline constexpr EnumName<Ownership> kOwnershipNames[] = {{"shared", Ownership::kShared},
                                                          {"exclusive", Ownership::kExclusive}};
inline constexpr EnumName<DestinationOrder> kDestinationOrderNames[] = {
    {"by_reception_timestamp", DestinationOrder::kByReceptionTimestamp},
    {"by_source_timestamp", DestinationOrder::kBySourceTimestamp}};

struct History {
  HistoryKind kind = HistoryKind::kKeepLast;
  int32_t depth = 1;
  bool operator==(const History&) const = default;
};

struct ResourceLimits {
  int32_t max_samples = kUnlimited;
  int32_t max_instances = kUnlimited;
  int32_t max_samples_per_instance = kUnlimited;
  bool operator==(const ResourceLimits&) const = default;
};

// What a transient-local writer keeps for late joiners (Cyclone serves late joiners from this,
// not from the writer's history).
struct DurabilityService {
  Duration service_cleanup_delay{0};
  History history;
  ResourceLimits resource_limits;
  bool operator==(const DurabilityService&) const = default;
};

// A fully resolved set of policies for one entity (a writer or a reader). Defaults are the
// DDS defaults for that role, so a resolved set compares equal to what dds_get_qos returns.
struct Policies {
  Reliability reliability = Reliability::kBestEffort;
  Duration max_blocking_time = std::chrono::milliseconds(100);
  History history;
  Durability durability = Durability::kVolatile;
  DurabilityService durability_service;
  Duration deadline = kInfinite;
  Duration latency_budget{0};
  Duration lifespan = kInfinite;  // writer only
  Liveliness liveliness = Liveliness::kAutomatic;
  Duration lease_duration = kInfinite;
  Ownership ownership = Ownership::kShared;
  int32_t ownership_strength = 0;  // writer only
  ResourceLimits resource_limits;
  int32_t transport_priority = 0;  // writer only
  DestinationOrder destination_order = DestinationOrder::kByReceptionTimestamp;
  bool autodispose_unregistered_instances = true;  // writer only

  bool operator==(const Policies&) const = default;
};

// The DDS default policies of a writer or a reader (they differ in reliability).
Policies default_policies(Role role);

// One policy by which a writer and a reader do not match (DDS request/offered rules).
struct Incompatibility {
  std::string policy;
  std::string writer_value;
  std::string reader_value;
};

// Empty when a writer with `writer` would match a reader with `reader`.
std::vector<Incompatibility> incompatibilities(const Policies& writer, const Policies& reader);

std::string to_string(Duration d);
std::string to_string(Reliability v);
std::string to_string(HistoryKind v);
std::string to_string(Durability v);
std::string to_string(Liveliness v);
std::string to_string(Ownership v);
std::string to_string(DestinationOrder v);

// A human-readable one-policy-per-line dump in the profile syntax, for logs and tools.
std::string describe(const Policies& p);

}  // namespace mitori::qos
