// What is on the domain, from the built-in discovery topics (DCPSParticipant, DCPSPublication,
// DCPSSubscription): participants with their host and process, and every writer and reader
// with its topic, type, QoS, partitions and advertised type information.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mitori/mesh/entity.hpp"
#include "mitori/mesh/participant.hpp"
#include "mitori/mesh/status.hpp"
#include "mitori/qos/policies.hpp"

namespace mitori::mesh {

std::string guid_string(const dds_guid_t& guid);

// Cyclone's own built-in and type-lookup endpoints: not topics anyone publishes on.
inline bool is_builtin_topic(std::string_view topic) { return topic.starts_with("DCPS"); }

struct ParticipantInfo {
  std::string key;
  std::string host;     // Cyclone's __Hostname property, "?" when the peer does not send it
  std::string process;  // __ProcessName
  std::string pid;      // __Pid
};

struct EndpointInfo {
  Side side;  // kWriter for a DCPSPublication entry, kReader for DCPSSubscription
  std::string key;
  std::string participant_key;
  std::string topic;
  std::string type_name;
  qos::Policies policies;
  std::vector<std::string> partitions;
  std::shared_ptr<const dds_typeinfo_t> type_info;  // null when the endpoint sends none
  bool own = false;                                 // belongs to this process's participant
};

class Discovery {
 public:
  explicit Discovery(const Participant& participant);
  Discovery(const Discovery&) = delete;
  Discovery& operator=(const Discovery&) = delete;

  // Takes what discovery has delivered since the last call; true when anything changed.
  bool update();
  // Updates for `settle` (discovery of an existing domain takes a few hundred ms on lo).
  void settle(std::chrono::nanoseconds settle);
  // Updates until `condition` holds or `timeout` passes; returns the condition.
  bool wait_for(const std::function<bool(const Discovery&)>& condition, std::chrono::nanoseconds timeout);

  // Endpoints of other participants (own ones only with `include_own`), optionally of one topic.
  std::vector<EndpointInfo> endpoints(const std::string& topic = {}, bool include_own = false) const;
  std::vector<EndpointInfo> writers(const std::string& topic, bool include_own = false) const;
  const ParticipantInfo* participant(const std::string& key) const;
  const std::map<std::string, ParticipantInfo>& participants() const { return participants_; }
  // Every topic some endpoint uses, sorted.
  std::vector<std::string> topics(bool include_own = false) const;
  const std::string& own_key() const { return own_key_; }

 private:
  bool take_participants();
  bool take_endpoints(dds_entity_t reader, Side side);

  std::string own_key_;
  Entity participant_reader_;
  Entity publication_reader_;
  Entity subscription_reader_;
  Entity waitset_;
  std::map<std::string, ParticipantInfo> participants_;
  std::map<std::string, EndpointInfo> endpoints_;
};

// The key (GUID) of the writer a sample came from, given the publication handle of its
// sample info: which host and process wrote it. Empty when the writer is gone already.
std::optional<std::string> matched_writer_key(dds_entity_t reader, dds_instance_handle_t publication);

// A copy of a type information that outlives the discovery sample it came from.
std::shared_ptr<const dds_typeinfo_t> copy_type_info(const dds_typeinfo_t* info);

// A reader QoS that matches every writer given: reliable and transient-local only when all
// of them offer it, deadline and liveliness no stricter than the loosest, ownership as theirs,
// history keep-all (a recorder or rate meter must not drop), their partitions. `downgrades`
// says what could not be matched as the first writer asked (mixed reliability, say).
inline constexpr int32_t kMatchingReaderMaxSamples = 2048;
struct MatchingQos {
  Qos qos;
  qos::Policies policies;
  std::vector<std::string> partitions;
  std::vector<std::string> downgrades;
};
// `keys_known`: the reader will be given the type's structure (RawReader), so instances and
// exclusive ownership hold per key.
MatchingQos reader_qos_matching(const std::vector<EndpointInfo>& writers, bool keys_known = false);

}  // namespace mitori::mesh
