#include "mitori/mesh/qos.hpp"

#include "mitori/mesh/error.hpp"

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

}  // namespace

Qos make_qos(const qos::Policies& p, qos::Role role) {
  Qos q;
  dds_qos_t* d = q.get();
  dds_qset_reliability(d,
                       p.reliability == qos::Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                     : DDS_RELIABILITY_BEST_EFFORT,
                       p.max_blocking_time.count());
  dds_qset_history(d, to_dds(p.history.kind), p.history.depth);
  dds_qset_durability(d, to_dds(p.durability));
  dds_qset_deadline(d, p.deadline.count());
  dds_qset_latency_budget(d, p.latency_budget.count());
  dds_qset_liveliness(d, to_dds(p.liveliness), p.lease_duration.count());
  dds_qset_ownership(d, p.ownership == qos::Ownership::kExclusive ? DDS_OWNERSHIP_EXCLUSIVE
                                                                  : DDS_OWNERSHIP_SHARED);
  dds_qset_resource_limits(d, p.resource_limits.max_samples, p.resource_limits.max_instances,
                           p.resource_limits.max_samples_per_instance);
  dds_qset_destination_order(d, p.destination_order == qos::DestinationOrder::kBySourceTimestamp
                                    ? DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP
                                    : DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
  if (role == qos::Role::kWriter) {
    const auto& ds = p.durability_service;
    dds_qset_durability_service(d, ds.service_cleanup_delay.count(), to_dds(ds.history.kind),
                                ds.history.depth, ds.resource_limits.max_samples,
                                ds.resource_limits.max_instances,
                                ds.resource_limits.max_samples_per_instance);
    dds_qset_lifespan(d, p.lifespan.count());
    dds_qset_ownership_strength(d, p.ownership_strength);
    dds_qset_transport_priority(d, p.transport_priority);
    dds_qset_writer_data_lifecycle(d, p.autodispose_unregistered_instances);
  }
  return q;
}

qos::Policies read_policies(const dds_qos_t* d, qos::Role role) {
  qos::Policies p = qos::default_policies(role);
  dds_reliability_kind_t rk{};
  dds_duration_t t = 0;
  if (dds_qget_reliability(d, &rk, &t)) {
    p.reliability = rk == DDS_RELIABILITY_RELIABLE ? qos::Reliability::kReliable
                                                   : qos::Reliability::kBestEffort;
    p.max_blocking_time = qos::Duration(t);
  }
  dds_history_kind_t hk{};
  int32_t depth = 0;
  if (dds_qget_history(d, &hk, &depth)) {
    p.history.kind = from_dds(hk);
    p.history.depth = depth;
  }
  dds_durability_kind_t dk{};
  if (dds_qget_durability(d, &dk)) p.durability = from_dds(dk);
  if (dds_qget_deadline(d, &t)) p.deadline = qos::Duration(t);
  if (dds_qget_latency_budget(d, &t)) p.latency_budget = qos::Duration(t);
  dds_liveliness_kind_t lk{};
  if (dds_qget_liveliness(d, &lk, &t)) {
    p.liveliness = from_dds(lk);
    p.lease_duration = qos::Duration(t);
  }
  dds_ownership_kind_t ok{};
  if (dds_qget_ownership(d, &ok)) {
    p.ownership = ok == DDS_OWNERSHIP_EXCLUSIVE ? qos::Ownership::kExclusive
                                                : qos::Ownership::kShared;
  }
  int32_t a = 0;
  int32_t b = 0;
  int32_t c = 0;
  if (dds_qget_resource_limits(d, &a, &b, &c)) p.resource_limits = {a, b, c};
  dds_destination_order_kind_t ok2{};
  if (dds_qget_destination_order(d, &ok2)) {
    p.destination_order = ok2 == DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP
                              ? qos::DestinationOrder::kBySourceTimestamp
                              : qos::DestinationOrder::kByReceptionTimestamp;
  }
  if (role == qos::Role::kWriter) {
    dds_history_kind_t dshk{};
    int32_t dsdepth = 0;
    if (dds_qget_durability_service(d, &t, &dshk, &dsdepth, &a, &b, &c)) {
      p.durability_service = {qos::Duration(t), {from_dds(dshk), dsdepth}, {a, b, c}};
    }
    if (dds_qget_lifespan(d, &t)) p.lifespan = qos::Duration(t);
    int32_t v = 0;
    if (dds_qget_ownership_strength(d, &v)) p.ownership_strength = v;
    if (dds_qget_transport_priority(d, &v)) p.transport_priority = v;
    bool autodispose = true;
    if (dds_qget_writer_data_lifecycle(d, &autodispose))
      p.autodispose_unregistered_instances = autodispose;
  }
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
