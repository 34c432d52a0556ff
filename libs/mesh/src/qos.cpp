#include "mitori/mesh/qos.hpp"

#include <array>
#include <type_traits>

#include "mitori/mesh/error.hpp"
#include "mitori/qos/policy_table.hpp"

namespace mitori::mesh {

namespace {

// mitori's infinite duration is nanoseconds::max(), the same value as DDS_INFINITY.
static_assert(qos::kInfinite.count() == DDS_INFINITY);

dds_history_kind_t to_dds(qos::HistoryKind k) {
  return k == qos::HistoryKind::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
}

qos::HistoryKind from_dds(dds_history_kind_t k) {
  return k == DDS_HISTORY_KEEP_ALL ? qos::HistoryKind::kKeepAll : qos::HistoryKind::kKeepLast;
}

dds_durability_kind_t to_dds(qos::Durability d) {
  switch (d) {
    case qos::Durability::kVolatile: return DDS_DURABILITY_VOLATILE;
    case qos::Durability::kTransientLocal: return DDS_DURABILITY_TRANSIENT_LOCAL;
    case qos::Durability::kTransient: return DDS_DURABILITY_TRANSIENT;
    case qos::Durability::kPersistent: return DDS_DURABILITY_PERSISTENT;
  }
  return DDS_DURABILITY_VOLATILE;
}

qos::Durability from_dds(dds_durability_kind_t d) {
  switch (d) {
    case DDS_DURABILITY_VOLATILE: return qos::Durability::kVolatile;
    case DDS_DURABILITY_TRANSIENT_LOCAL: return qos::Durability::kTransientLocal;
    case DDS_DURABILITY_TRANSIENT: return qos::Durability::kTransient;
    case DDS_DURABILITY_PERSISTENT: return qos::Durability::kPersistent;
  }
  return qos::Durability::kVolatile;
}

dds_liveliness_kind_t to_dds(qos::Liveliness l) {
  switch (l) {
    case qos::Liveliness::kAutomatic: return DDS_LIVELINESS_AUTOMATIC;
    case qos::Liveliness::kManualByParticipant: return DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
    case qos::Liveliness::kManualByTopic: return DDS_LIVELINESS_MANUAL_BY_TOPIC;
  }
  return DDS_LIVELINESS_AUTOMATIC;
}

qos::Liveliness from_dds(dds_liveliness_kind_t l) {
  switch (l) {
    case DDS_LIVELINESS_AUTOMATIC: return qos::Liveliness::kAutomatic;
    case DDS_LIVELINESS_MANUAL_BY_PARTICIPANT: return qos::Liveliness::kManualByParticipant;
    case DDS_LIVELINESS_MANUAL_BY_TOPIC: return qos::Liveliness::kManualByTopic;
  }
  return qos::Liveliness::kAutomatic;
}

// How each policy of qos::kPolicies is set on and read from a dds_qos_t, in the table's order.
// `get` leaves the policy as it is when the QoS object lacks it.
struct DdsPolicy {
  qos::PolicyId id;
  void (*set)(dds_qos_t*, const qos::Policies&);
  void (*get)(const dds_qos_t*, qos::Policies&);
};

using P = qos::Policies;

dds_duration_t to_raw(qos::Duration d) { return d.count(); }
int32_t to_raw(int32_t v) { return v; }

// A policy of one value, set and read by a dds_qset_*/dds_qget_* pair.
template <auto Member, auto Set, auto Get>
constexpr DdsPolicy one_value(qos::PolicyId id) {
  return {id, [](dds_qos_t* d, const P& p) { Set(d, to_raw(p.*Member)); },
          [](const dds_qos_t* d, P& p) {
            decltype(to_raw(p.*Member)) v{};
            if (Get(d, &v)) p.*Member = std::remove_reference_t<decltype(p.*Member)>(v);
          }};
}

constexpr std::array<DdsPolicy, qos::kPolicies.size()> kDdsPolicies{{
    {qos::PolicyId::kReliability,
     [](dds_qos_t* d, const P& p) {
       dds_qset_reliability(
           d, p.reliability == qos::Reliability::kReliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
           p.max_blocking_time.count());
     },
     [](const dds_qos_t* d, P& p) {
       dds_reliability_kind_t k{};
       dds_duration_t t = 0;
       if (!dds_qget_reliability(d, &k, &t)) return;
       p.reliability = k == DDS_RELIABILITY_RELIABLE ? qos::Reliability::kReliable : qos::Reliability::kBestEffort;
       p.max_blocking_time = qos::Duration(t);
     }},
    {qos::PolicyId::kHistory,
     [](dds_qos_t* d, const P& p) { dds_qset_history(d, to_dds(p.history.kind), p.history.depth); },
     [](const dds_qos_t* d, P& p) {
       dds_history_kind_t k{};
       int32_t depth = 0;
       if (dds_qget_history(d, &k, &depth)) p.history = {from_dds(k), depth};
     }},
    {qos::PolicyId::kDurability, [](dds_qos_t* d, const P& p) { dds_qset_durability(d, to_dds(p.durability)); },
     [](const dds_qos_t* d, P& p) {
       dds_durability_kind_t k{};
       if (dds_qget_durability(d, &k)) p.durability = from_dds(k);
     }},
    {qos::PolicyId::kDurabilityService,
     [](dds_qos_t* d, const P& p) {
       const auto& ds = p.durability_service;
       dds_qset_durability_service(d, ds.service_cleanup_delay.count(), to_dds(ds.history.kind), ds.history.depth,
                                   ds.resource_limits.max_samples, ds.resource_limits.max_instances,
                                   ds.resource_limits.max_samples_per_instance);
     },
     [](const dds_qos_t* d, P& p) {
       dds_duration_t t = 0;
       dds_history_kind_t k{};
       int32_t depth = 0, a = 0, b = 0, c = 0;
       if (dds_qget_durability_service(d, &t, &k, &depth, &a, &b, &c))
         p.durability_service = {qos::Duration(t), {from_dds(k), depth}, {a, b, c}};
     }},
    one_value<&P::deadline, dds_qset_deadline, dds_qget_deadline>(qos::PolicyId::kDeadline),
    one_value<&P::latency_budget, dds_qset_latency_budget, dds_qget_latency_budget>(qos::PolicyId::kLatencyBudget),
    one_value<&P::lifespan, dds_qset_lifespan, dds_qget_lifespan>(qos::PolicyId::kLifespan),
    {qos::PolicyId::kLiveliness,
     [](dds_qos_t* d, const P& p) { dds_qset_liveliness(d, to_dds(p.liveliness), p.lease_duration.count()); },
     [](const dds_qos_t* d, P& p) {
       dds_liveliness_kind_t k{};
       dds_duration_t t = 0;
       if (!dds_qget_liveliness(d, &k, &t)) return;
       p.liveliness = from_dds(k);
       p.lease_duration = qos::Duration(t);
     }},
    {qos::PolicyId::kOwnership,
     [](dds_qos_t* d, const P& p) {
       dds_qset_ownership(d,
                          p.ownership == qos::Ownership::kExclusive ? DDS_OWNERSHIP_EXCLUSIVE : DDS_OWNERSHIP_SHARED);
     },
     [](const dds_qos_t* d, P& p) {
       dds_ownership_kind_t k{};
       if (dds_qget_ownership(d, &k))
         p.ownership = k == DDS_OWNERSHIP_EXCLUSIVE ? qos::Ownership::kExclusive : qos::Ownership::kShared;
     }},
    one_value<&P::ownership_strength, dds_qset_ownership_strength, dds_qget_ownership_strength>(
        qos::PolicyId::kOwnershipStrength),
    {qos::PolicyId::kResourceLimits,
     [](dds_qos_t* d, const P& p) {
       dds_qset_resource_limits(d, p.resource_limits.max_samples, p.resource_limits.max_instances,
                                p.resource_limits.max_samples_per_instance);
     },
     [](const dds_qos_t* d, P& p) {
       int32_t a = 0, b = 0, c = 0;
       if (dds_qget_resource_limits(d, &a, &b, &c)) p.resource_limits = {a, b, c};
     }},
    one_value<&P::transport_priority, dds_qset_transport_priority, dds_qget_transport_priority>(
        qos::PolicyId::kTransportPriority),
    {qos::PolicyId::kDestinationOrder,
     [](dds_qos_t* d, const P& p) {
       dds_qset_destination_order(d, p.destination_order == qos::DestinationOrder::kBySourceTimestamp
                                         ? DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP
                                         : DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
     },
     [](const dds_qos_t* d, P& p) {
       dds_destination_order_kind_t k{};
       if (dds_qget_destination_order(d, &k))
         p.destination_order = k == DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP
                                   ? qos::DestinationOrder::kBySourceTimestamp
                                   : qos::DestinationOrder::kByReceptionTimestamp;
     }},
    {qos::PolicyId::kWriterDataLifecycle,
     [](dds_qos_t* d, const P& p) { dds_qset_writer_data_lifecycle(d, p.autodispose_unregistered_instances); },
     [](const dds_qos_t* d, P& p) {
       bool autodispose = true;
       if (dds_qget_writer_data_lifecycle(d, &autodispose)) p.autodispose_unregistered_instances = autodispose;
     }},
}};

constexpr bool every_policy_translated() {
  for (size_t i = 0; i < kDdsPolicies.size(); ++i)
    if (kDdsPolicies[i].id != qos::kPolicies[i].id) return false;
  return true;
}
static_assert(every_policy_translated(), "kDdsPolicies must follow qos::kPolicies entry by entry");

}  // namespace

Qos make_qos(const qos::Policies& p, qos::Role role) {
  Qos q;
  for (const auto& policy : qos::kPolicies)
    if (qos::applies_to(policy, role)) kDdsPolicies[static_cast<size_t>(policy.id)].set(q.get(), p);
  return q;
}

qos::Policies read_policies(const dds_qos_t* d, qos::Role role) {
  qos::Policies p = qos::default_policies(role);
  for (const auto& policy : qos::kPolicies)
    if (qos::applies_to(policy, role)) kDdsPolicies[static_cast<size_t>(policy.id)].get(d, p);
  return p;
}

qos::Policies entity_policies(dds_entity_t entity, qos::Role role) {
  Qos q;
  MITORI_DDS(dds_get_qos(entity, q.get()));
  return read_policies(q.get(), role);
}

const char* policy_name(dds_qos_policy_id_t id) {
  switch (id) {
    case DDS_USERDATA_QOS_POLICY_ID: return "user_data";
    case DDS_DURABILITY_QOS_POLICY_ID: return "durability";
    case DDS_PRESENTATION_QOS_POLICY_ID: return "presentation";
    case DDS_DEADLINE_QOS_POLICY_ID: return "deadline";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID: return "latency_budget";
    case DDS_OWNERSHIP_QOS_POLICY_ID: return "ownership";
    case DDS_OWNERSHIPSTRENGTH_QOS_POLICY_ID: return "ownership_strength";
    case DDS_LIVELINESS_QOS_POLICY_ID: return "liveliness";
    case DDS_TIMEBASEDFILTER_QOS_POLICY_ID: return "time_based_filter";
    case DDS_PARTITION_QOS_POLICY_ID: return "partition";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "reliability";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID: return "destination_order";
    case DDS_HISTORY_QOS_POLICY_ID: return "history";
    case DDS_RESOURCELIMITS_QOS_POLICY_ID: return "resource_limits";
    case DDS_ENTITYFACTORY_QOS_POLICY_ID: return "entity_factory";
    case DDS_WRITERDATALIFECYCLE_QOS_POLICY_ID: return "writer_data_lifecycle";
    case DDS_READERDATALIFECYCLE_QOS_POLICY_ID: return "reader_data_lifecycle";
    case DDS_TOPICDATA_QOS_POLICY_ID: return "topic_data";
    case DDS_GROUPDATA_QOS_POLICY_ID: return "group_data";
    case DDS_TRANSPORTPRIORITY_QOS_POLICY_ID: return "transport_priority";
    case DDS_LIFESPAN_QOS_POLICY_ID: return "lifespan";
    case DDS_DURABILITYSERVICE_QOS_POLICY_ID: return "durability_service";
    case DDS_PROPERTY_QOS_POLICY_ID: return "property";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID: return "type_consistency";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "data_representation";
    default: return "unknown";
  }
}

}  // namespace mitori::mesh

namespace mitori::mesh {

void set_partitions(Qos& q, const std::vector<std::string>& partitions) {
  if (partitions.empty()) return;
  std::vector<const char*> names;
  names.reserve(partitions.size());
  for (const auto& p : partitions) names.push_back(p.c_str());
  dds_qset_partition(q.get(), static_cast<uint32_t>(names.size()), names.data());
}

std::vector<std::string> read_partitions(const dds_qos_t* q) {
  uint32_t n = 0;
  char** ps = nullptr;
  std::vector<std::string> out;
  if (q == nullptr || !dds_qget_partition(q, &n, &ps)) return out;
  for (uint32_t i = 0; i < n; ++i) {
    out.emplace_back(ps[i]);
    dds_free(ps[i]);
  }
  dds_free(ps);
  return out;
}

std::optional<std::string> read_property(const dds_qos_t* q, const char* name) {
  char* value = nullptr;
  if (q == nullptr || !dds_qget_prop(q, name, &value)) return std::nullopt;
  std::string out(value != nullptr ? value : "");
  dds_free(value);
  return out;
}

}  // namespace mitori::mesh
