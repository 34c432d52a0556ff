#include "recorded_qos.hpp"

#include <array>

#include "live.hpp"

namespace mitori::tools {
namespace {

nlohmann::json duration(qos::Duration d) {
  if (d == qos::kInfinite) return "infinite";
  return d.count();
}

qos::Duration duration_of(const nlohmann::json& j) {
  if (j.is_string() && j.get<std::string>() == "infinite") return qos::kInfinite;
  if (!j.is_number_integer()) throw ToolError("qos: a duration must be nanoseconds or \"infinite\"");
  return qos::Duration(j.get<int64_t>());
}

template <class E>
E pick(const nlohmann::json& j, const char* field, std::initializer_list<std::pair<const char*, E>> names, E fallback) {
  if (!j.contains(field)) return fallback;
  const auto text = j.at(field).get<std::string>();
  for (const auto& [n, v] : names)
    if (text == n) return v;
  throw ToolError(std::string("qos: unknown ") + field + " '" + text + "'");
}

}  // namespace

nlohmann::json policies_to_json(const qos::Policies& p) {
  return {
      {"reliability", qos::to_string(p.reliability)},
      {"max_blocking_time_ns", duration(p.max_blocking_time)},
      {"history", qos::to_string(p.history.kind)},
      {"history_depth", p.history.depth},
      {"durability", qos::to_string(p.durability)},
      {"durability_service_history", qos::to_string(p.durability_service.history.kind)},
      {"durability_service_depth", p.durability_service.history.depth},
      {"deadline_ns", duration(p.deadline)},
      {"latency_budget_ns", duration(p.latency_budget)},
      {"lifespan_ns", duration(p.lifespan)},
      {"liveliness", qos::to_string(p.liveliness)},
      {"lease_duration_ns", duration(p.lease_duration)},
      {"ownership", qos::to_string(p.ownership)},
      {"ownership_strength", p.ownership_strength},
      {"destination_order", qos::to_string(p.destination_order)},
      {"transport_priority", p.transport_priority},
  };
}

qos::Policies policies_from_json(const nlohmann::json& j) {
  qos::Policies p = qos::default_policies(qos::Role::kWriter);
  try {
    using namespace qos;
    p.reliability = pick(j, "reliability", {{to_string(Reliability::kReliable).c_str(), Reliability::kReliable},
                                            {to_string(Reliability::kBestEffort).c_str(), Reliability::kBestEffort}}, p.reliability);
    p.history.kind = pick(j, "history", {{to_string(HistoryKind::kKeepAll).c_str(), HistoryKind::kKeepAll},
                                         {to_string(HistoryKind::kKeepLast).c_str(), HistoryKind::kKeepLast}}, p.history.kind);
    if (j.contains("history_depth")) p.history.depth = j.at("history_depth").get<int32_t>();
    p.durability = pick(j, "durability", {{to_string(Durability::kVolatile).c_str(), Durability::kVolatile},
                                          {to_string(Durability::kTransientLocal).c_str(), Durability::kTransientLocal},
                                          {to_string(Durability::kTransient).c_str(), Durability::kTransient},
                                          {to_string(Durability::kPersistent).c_str(), Durability::kPersistent}}, p.durability);
    p.durability_service.history.kind =
        pick(j, "durability_service_history", {{to_string(HistoryKind::kKeepAll).c_str(), HistoryKind::kKeepAll},
                                               {to_string(HistoryKind::kKeepLast).c_str(), HistoryKind::kKeepLast}},
             p.durability_service.history.kind);
    if (j.contains("durability_service_depth"))
      p.durability_service.history.depth = j.at("durability_service_depth").get<int32_t>();
    if (j.contains("max_blocking_time_ns")) p.max_blocking_time = duration_of(j.at("max_blocking_time_ns"));
    if (j.contains("deadline_ns")) p.deadline = duration_of(j.at("deadline_ns"));
    if (j.contains("latency_budget_ns")) p.latency_budget = duration_of(j.at("latency_budget_ns"));
    if (j.contains("lifespan_ns")) p.lifespan = duration_of(j.at("lifespan_ns"));
    if (j.contains("lease_duration_ns")) p.lease_duration = duration_of(j.at("lease_duration_ns"));
    p.liveliness = pick(j, "liveliness", {{to_string(Liveliness::kAutomatic).c_str(), Liveliness::kAutomatic},
                                          {to_string(Liveliness::kManualByParticipant).c_str(), Liveliness::kManualByParticipant},
                                          {to_string(Liveliness::kManualByTopic).c_str(), Liveliness::kManualByTopic}}, p.liveliness);
    p.ownership = pick(j, "ownership", {{to_string(Ownership::kShared).c_str(), Ownership::kShared},
                                        {to_string(Ownership::kExclusive).c_str(), Ownership::kExclusive}}, p.ownership);
    if (j.contains("ownership_strength")) p.ownership_strength = j.at("ownership_strength").get<int32_t>();
    p.destination_order = pick(j, "destination_order",
                               {{to_string(DestinationOrder::kByReceptionTimestamp).c_str(), DestinationOrder::kByReceptionTimestamp},
                                {to_string(DestinationOrder::kBySourceTimestamp).c_str(), DestinationOrder::kBySourceTimestamp}},
                               p.destination_order);
    if (j.contains("transport_priority")) p.transport_priority = j.at("transport_priority").get<int32_t>();
  } catch (const nlohmann::json::exception& e) {
    throw ToolError(std::string("qos: ") + e.what());
  }
  return p;
}

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string base64_encode(const std::vector<std::byte>& data) {
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const uint32_t v = (std::to_integer<uint32_t>(data[i]) << 16) | (std::to_integer<uint32_t>(data[i + 1]) << 8) |
                       std::to_integer<uint32_t>(data[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  const size_t rest = data.size() - i;
  if (rest > 0) {
    uint32_t v = std::to_integer<uint32_t>(data[i]) << 16;
    if (rest == 2) v |= std::to_integer<uint32_t>(data[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::vector<std::byte> base64_decode(const std::string& text) {
  std::array<int, 256> value{};
  value.fill(-1);
  for (int i = 0; i < 64; ++i) value[static_cast<unsigned char>(kAlphabet[i])] = i;
  std::vector<std::byte> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const int v = value[static_cast<unsigned char>(c)];
    if (v < 0) throw ToolError("malformed base64 in the recording's channel metadata");
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::byte>((acc >> bits) & 0xff));
    }
  }
  return out;
}

std::map<std::string, std::string> channel_metadata(const qos::Policies& writer_qos,
                                                    const std::vector<std::string>& partitions,
                                                    const mesh::TypeBlobs& type) {
  return {
      {kMetaQos, policies_to_json(writer_qos).dump()},
      {kMetaPartitions, nlohmann::json(partitions).dump()},
      {kMetaTypeName, type.type_name},
      {kMetaKeyed, type.keyed ? "true" : "false"},
      {kMetaTypeInformation, base64_encode(type.type_information)},
      {kMetaTypeMapping, base64_encode(type.type_mapping)},
  };
}

RecordedChannel read_channel_metadata(const std::string& topic,
                                      const std::map<std::string, std::string>& metadata) {
  auto get = [&](const char* key) -> const std::string& {
    auto it = metadata.find(key);
    if (it == metadata.end())
      throw ToolError("channel '" + topic + "' has no '" + key + "' metadata: not recorded by mitori record?");
    return it->second;
  };
  RecordedChannel c;
  try {
    c.policies = policies_from_json(nlohmann::json::parse(get(kMetaQos)));
    c.partitions = nlohmann::json::parse(get(kMetaPartitions)).get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw ToolError("channel '" + topic + "': malformed qos/partitions metadata: " + e.what());
  }
  c.type.type_name = get(kMetaTypeName);
  c.type.keyed = get(kMetaKeyed) == "true";
  c.type.type_information = base64_decode(get(kMetaTypeInformation));
  c.type.type_mapping = base64_decode(get(kMetaTypeMapping));
  return c;
}

}  // namespace mitori::tools
