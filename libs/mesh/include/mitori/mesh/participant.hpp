// A participant on one DDS domain, with the QoS configuration that decides every topic's QoS.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "mitori/mesh/entity.hpp"
#include "mitori/mesh/error.hpp"
#include "mitori/mesh/qos.hpp"
#include "mitori/qos/catalogue.hpp"

namespace mitori::mesh {

// The domain a process uses unless told otherwise: $MITORI_DOMAIN when it is a valid domain id
// (0-232), else 0. Services and tools share it, so one variable moves a whole lab's mesh.
int default_domain();

struct ParticipantOptions {
  // A Cyclone configuration (XML text or file:// URI). When set, the domain is created with
  // it instead of CYCLONEDDS_URI, so one process can hold domains with different settings.
  std::string cyclone_config;
};

class Participant {
 public:
  // The configuration must outlive the participant and everything created from it.
  Participant(dds_domainid_t domain, const qos::QosConfig& config, const ParticipantOptions& options = {});

  dds_entity_t handle() const { return participant_.get(); }
  dds_domainid_t domain_id() const { return domain_id_; }
  const qos::QosConfig& qos_config() const { return config_; }

  // The catalogue entry of a topic, checked against the C type's IDL name. Throws SetupError.
  const qos::TopicEntry& topic_entry(const std::string& topic, std::string_view type_name) const;

  // What a writer or reader is built from: its topic entity, the profile that applies (the
  // catalogue's unless `profile_override` names another) and that profile's QoS for `role`.
  struct TopicBinding {
    Entity topic;
    std::string profile;
    Qos qos;
  };
  TopicBinding bind_topic(const std::string& topic, const dds_topic_descriptor_t& type, qos::Role role,
                          const std::string& profile_override) const;

 private:
  dds_domainid_t domain_id_;
  const qos::QosConfig& config_;
  Entity domain_;  // only when created with its own configuration
  Entity participant_;
};

}  // namespace mitori::mesh
