#include "mitori/mesh/participant.hpp"

namespace mitori::mesh {

Participant::Participant(dds_domainid_t domain, const qos::QosConfig& config,
                         const ParticipantOptions& options)
    : domain_id_(domain), config_(config) {
  if (!options.cyclone_config.empty()) {
    domain_ = Entity(MITORI_DDS(dds_create_domain(domain, options.cyclone_config.c_str())));
  }
  participant_ = Entity(MITORI_DDS(dds_create_participant(domain, nullptr, nullptr)));
}

const qos::TopicEntry& Participant::topic_entry(const std::string& topic,
                                                std::string_view type_name) const {
  const qos::TopicEntry* e = config_.catalogue.find(topic);
  if (e == nullptr) throw SetupError("topic '" + topic + "' is not in the topic catalogue");
  if (e->type_name != type_name)
    throw SetupError("topic '" + topic + "' carries " + e->type_name +
                     " in the catalogue, not " + std::string(type_name));
  return *e;
}

}  // namespace mitori::mesh
