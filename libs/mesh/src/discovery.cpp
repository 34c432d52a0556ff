#include "mitori/mesh/discovery.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <set>

#include "mitori/mesh/error.hpp"
#include "mitori/mesh/qos.hpp"

namespace mitori::mesh {

std::string guid_string(const dds_guid_t& guid) {
  std::string out;
  out.reserve(35);
  for (size_t i = 0; i < sizeof(guid.v); ++i) {
    std::array<char, 3> b{};
    std::snprintf(b.data(), b.size(), "%02x", guid.v[i]);
    out += b.data();
    if (i % 4 == 3 && i + 1 < sizeof(guid.v)) out += ':';
  }
  return out;
}

namespace {

// The participant part of a GUID (its first 12 bytes) is what endpoints share with it.
std::string participant_prefix(const std::string& key) { return key.substr(0, 26); }

// Takes every sample of a built-in reader with a loan, always returning it: a loan kept across
// takes makes Cyclone treat it as caller memory and free it (heap corruption).
template <class Sample, class Fn>
bool drain(dds_entity_t reader, Fn&& fn) {
  bool changed = false;
  for (;;) {
    std::array<void*, 32> buf{};
    std::array<dds_sample_info_t, 32> info{};
    const int n = dds_take(reader, buf.data(), info.data(), buf.size(), static_cast<uint32_t>(buf.size()));
    if (n <= 0) break;
    struct LoanBack {
      dds_entity_t reader;
      std::array<void*, 32>& buf;
      int n;
      ~LoanBack() { dds_return_loan(reader, buf.data(), n); }
    } loan{reader, buf, n};
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      fn(*static_cast<const Sample*>(buf[k]), info[k]);
    }
    changed = true;
  }
  return changed;
}

}  // namespace

Discovery::Discovery(const Participant& participant) {
  dds_guid_t guid;
  MITORI_DDS(dds_get_guid(participant.handle(), &guid));
  own_key_ = guid_string(guid);
  const dds_entity_t pp = participant.handle();
  participant_reader_ = Entity(MITORI_DDS(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr)));
  publication_reader_ = Entity(MITORI_DDS(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr)));
  subscription_reader_ =
      Entity(MITORI_DDS(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr)));
  waitset_ = Entity(MITORI_DDS(dds_create_waitset(pp)));
  for (dds_entity_t r : {participant_reader_.get(), publication_reader_.get(), subscription_reader_.get()}) {
    const dds_entity_t cond = MITORI_DDS(dds_create_readcondition(r, DDS_ANY_STATE));
    MITORI_DDS(dds_waitset_attach(waitset_.get(), cond, 0));
  }
}

bool Discovery::take_participants() {
  return drain<dds_builtintopic_participant_t>(
      participant_reader_.get(), [this](const dds_builtintopic_participant_t& p, const dds_sample_info_t& info) {
        const std::string key = guid_string(p.key);
        if (info.instance_state != DDS_ALIVE_INSTANCE_STATE) {
          participants_.erase(key);
          return;
        }
        if (!info.valid_data) return;
        ParticipantInfo pi;
        pi.key = key;
        pi.host = read_property(p.qos, "__Hostname").value_or("?");
        pi.process = read_property(p.qos, "__ProcessName").value_or("?");
        pi.pid = read_property(p.qos, "__Pid").value_or("?");
        participants_[key] = std::move(pi);
      });
}

bool Discovery::take_endpoints(dds_entity_t reader, Side side) {
  return drain<dds_builtintopic_endpoint_t>(reader, [this, side](const dds_builtintopic_endpoint_t& e,
                                                                 const dds_sample_info_t& info) {
    const std::string key = guid_string(e.key);
    if (info.instance_state != DDS_ALIVE_INSTANCE_STATE) {
      endpoints_.erase(key);
      return;
    }
    if (!info.valid_data) return;
    EndpointInfo ep;
    ep.side = side;
    ep.key = key;
    ep.participant_key = guid_string(e.participant_key);
    ep.topic = e.topic_name != nullptr ? e.topic_name : "";
    ep.type_name = e.type_name != nullptr ? e.type_name : "";
    const auto role = side == Side::kWriter ? qos::Role::kWriter : qos::Role::kReader;
    ep.policies = read_policies(e.qos, role);
    ep.partitions = read_partitions(e.qos);
    const dds_typeinfo_t* ti = nullptr;
    // The type information points into the sample's QoS: copy it before the loan goes back.
    if (dds_builtintopic_get_endpoint_type_info(const_cast<dds_builtintopic_endpoint_t*>(&e), &ti) == DDS_RETCODE_OK)
      ep.type_info = copy_type_info(ti);
    ep.own = participant_prefix(ep.participant_key) == participant_prefix(own_key_);
    endpoints_[key] = std::move(ep);
  });
}

bool Discovery::update() {
  bool changed = take_participants();
  changed = take_endpoints(publication_reader_.get(), Side::kWriter) || changed;
  changed = take_endpoints(subscription_reader_.get(), Side::kReader) || changed;
  return changed;
}

void Discovery::settle(std::chrono::nanoseconds settle) {
  wait_for([](const Discovery&) { return false; }, settle);
}

bool Discovery::wait_for(const std::function<bool(const Discovery&)>& condition, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  update();
  while (!condition(*this)) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left.count() <= 0) return false;
    const auto slice = std::min<std::chrono::nanoseconds>(left, std::chrono::milliseconds(50));
    dds_waitset_wait(waitset_.get(), nullptr, 0, slice.count());
    update();
  }
  return true;
}

std::vector<EndpointInfo> Discovery::endpoints(const std::string& topic, bool include_own) const {
  std::vector<EndpointInfo> out;
  for (const auto& [key, ep] : endpoints_) {
    if (!topic.empty() && ep.topic != topic) continue;
    if (ep.own && !include_own) continue;
    out.push_back(ep);
  }
  return out;
}

std::vector<EndpointInfo> Discovery::writers(const std::string& topic, bool include_own) const {
  auto all = endpoints(topic, include_own);
  std::erase_if(all, [](const EndpointInfo& e) { return e.side != Side::kWriter; });
  return all;
}

const ParticipantInfo* Discovery::participant(const std::string& key) const {
  auto it = participants_.find(key);
  return it == participants_.end() ? nullptr : &it->second;
}

std::vector<std::string> Discovery::topics(bool include_own) const {
  std::set<std::string> names;
  for (const auto& [key, ep] : endpoints_) {
    if (ep.own && !include_own) continue;
    if (is_builtin_topic(ep.topic)) continue;
    names.insert(ep.topic);
  }
  return {names.begin(), names.end()};
}

std::optional<std::string> matched_writer_key(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (ep == nullptr) return std::nullopt;
  std::string key = guid_string(ep->key);
  dds_builtintopic_free_endpoint(ep);
  return key;
}

MatchingQos reader_qos_matching(const std::vector<EndpointInfo>& writers, bool keys_known) {
  MatchingQos m;
  qos::Policies& p = m.policies;
  p = qos::default_policies(qos::Role::kReader);
  p.history = {qos::HistoryKind::kKeepAll, 1};
  // Bounded: a consumer that falls behind throttles reliable writers and shows best-effort
  // overflow as rejected samples, instead of growing without limit.
  p.resource_limits.max_samples = kMatchingReaderMaxSamples;
  if (writers.empty()) {
    m.qos = make_qos(p, qos::Role::kReader);
    return m;
  }
  bool all_reliable = true, any_reliable = false;
  bool all_tl = true, any_tl = false;
  std::set<std::string> partitions;
  bool default_partition = false;
  qos::Duration deadline{0};
  qos::Duration lease{0};
  bool any_exclusive = false, any_shared = false;
  for (const auto& w : writers) {
    const bool rel = w.policies.reliability == qos::Reliability::kReliable;
    all_reliable = all_reliable && rel;
    any_reliable = any_reliable || rel;
    const bool tl = w.policies.durability != qos::Durability::kVolatile;
    all_tl = all_tl && tl;
    any_tl = any_tl || tl;
    deadline = std::max(deadline, w.policies.deadline);
    lease = std::max(lease, w.policies.lease_duration);
    (w.policies.ownership == qos::Ownership::kExclusive ? any_exclusive : any_shared) = true;
    if (w.partitions.empty()) default_partition = true;
    for (const auto& part : w.partitions) partitions.insert(part);
    if (w.policies.destination_order == qos::DestinationOrder::kByReceptionTimestamp)
      p.destination_order = qos::DestinationOrder::kByReceptionTimestamp;
  }
  p.reliability = all_reliable ? qos::Reliability::kReliable : qos::Reliability::kBestEffort;
  if (any_reliable && !all_reliable)
    m.downgrades.push_back(
        "reliability: some writers are best-effort, so the reader is best-effort "
        "(samples from reliable writers may be lost under load)");
  p.durability = all_tl ? qos::Durability::kTransientLocal : qos::Durability::kVolatile;
  if (any_tl && !all_tl)
    m.downgrades.push_back(
        "durability: some writers are volatile, so the reader is volatile "
        "(no history from the transient-local writers)");
  // The reader may ask for no more than the loosest writer offers.
  p.deadline = deadline;
  p.lease_duration = lease;
  if (any_exclusive && any_shared)
    m.downgrades.push_back("ownership: writers mix shared and exclusive; matching the shared ones");
  p.ownership = any_exclusive && !any_shared ? qos::Ownership::kExclusive : qos::Ownership::kShared;
  if (p.ownership == qos::Ownership::kExclusive && !keys_known)
    m.downgrades.push_back(
        "ownership: exclusive; without the type a raw reader sees every key as one instance, so only "
        "the strongest writer's samples arrive");
  if (!partitions.empty()) {
    if (default_partition) partitions.insert("");
    m.partitions.assign(partitions.begin(), partitions.end());
  }
  m.qos = make_qos(p, qos::Role::kReader);
  set_partitions(m.qos, m.partitions);
  return m;
}

}  // namespace mitori::mesh
