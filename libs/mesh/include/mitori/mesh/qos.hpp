// Translation between mitori::qos policies and Cyclone QoS objects. The only place in mitori
// where dds_qset_* is called.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mitori/mesh/entity.hpp"
#include "mitori/qos/policies.hpp"

namespace mitori::mesh {

// A Cyclone QoS with every policy of `p` that applies to `role` set.
Qos make_qos(const qos::Policies& p, qos::Role role);

// The policies of a QoS object, DDS defaults where a policy is absent.
qos::Policies read_policies(const dds_qos_t* q, qos::Role role);

// The policies of a live writer or reader, read back with dds_get_qos.
qos::Policies entity_policies(dds_entity_t entity, qos::Role role);

// Partitions are not profile policies: tools mirror the partitions of the writers they find.
void set_partitions(Qos& q, const std::vector<std::string>& partitions);
std::vector<std::string> read_partitions(const dds_qos_t* q);
// A property (e.g. Cyclone's "__Hostname" on discovered participants), if present.
std::optional<std::string> read_property(const dds_qos_t* q, const char* name);

// Name of a DDS QoS policy id (as carried by the incompatible-QoS statuses).
const char* policy_name(dds_qos_policy_id_t id);

}  // namespace mitori::mesh
