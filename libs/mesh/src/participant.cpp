#include "mitori/mesh/participant.hpp"

#include <cstdlib>

namespace mitori::mesh {

int default_domain() {
  const char* env = std::getenv("MITORI_DOMAIN");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  return (*end == '\0' && v >= 0 && v <= 232) ? static_cast<int>(v) : 0;
}

Participant::Participant(dds_domainid_t domain, const qos::QosConfig& config, const ParticipantOptions& options)
    : domain_id_(domain), config_(config) {
  if (!options.cyclone_config.empty()) {
    domain_ = Entity(MITORI_DDS(dds_create_domain(domain, options.cyclone_config.c_str())));
  }
  participant_ = Entity(MITORI_DDS(dds_create_participant(domain, nullptr, nullptr)));
}

const qos::TopicEntry& Participant::topic_entry(const std::string& topic, std::string_view type_name) const {
  const qos::TopicEntry* e = config_.catalogue.find(topic);
  if (e == nullptr) throw SetupError("topic '" + topic + "' is not in the topic catalogue");
  if (e->type_name != type_name)
    throw SetupError("topic '" + topic + "' carries " + e->type_name + " in the catalogue, not " +
                     std::string(type_name));
  return *e;
}

Participant::TopicBinding Participant::bind_topic(const std::string& topic, const dds_topic_descriptor_t& type,
                                                  qos::Role role, const std::string& profile_override) const {
  const auto& entry = topic_entry(topic, type.m_typename);
  TopicBinding b;
  b.profile = profile_override.empty() ? entry.profile : profile_override;
  b.qos = make_qos(config_.profiles.resolve(b.profile, role), role);
  // The topic gets no QoS of its own: Cyclone refuses a second creation of a topic with a
  // different QoS, and the writers and readers carry the policies that matter.
  b.topic = Entity(MITORI_DDS(dds_create_topic(participant_.get(), &type, topic.c_str(), nullptr, nullptr)));
  return b;
}

}  // namespace mitori::mesh
