#include "recorded_qos.hpp"

#include <array>

#include "live.hpp"
#include "mitori/qos/policy_table.hpp"
#include "mitori/qos/profiles.hpp"

namespace mitori::tools {
namespace {

// Recordings made before the policy table kept durations as "<policy>_ns" numbers and the
// history depths as keys of their own; they still play.
qos::Duration legacy_duration(const nlohmann::json& j) {
  if (j.is_string() && j.get<std::string>() == "infinite") return qos::kInfinite;
  if (!j.is_number_integer()) throw ToolError("qos: a duration must be nanoseconds or \"infinite\"");
  return qos::Duration(j.get<int64_t>());
}

void read_legacy_keys(const nlohmann::json& j, qos::Policies& p) {
  const std::pair<const char*, qos::Duration qos::Policies::*> durations[] = {
      {"max_blocking_time_ns", &qos::Policies::max_blocking_time},
      {"deadline_ns", &qos::Policies::deadline},
      {"latency_budget_ns", &qos::Policies::latency_budget},
      {"lifespan_ns", &qos::Policies::lifespan},
      {"lease_duration_ns", &qos::Policies::lease_duration}};
  for (const auto& [key, member] : durations)
    if (j.contains(key)) p.*member = legacy_duration(j.at(key));
  if (j.contains("history_depth")) p.history.depth = j.at("history_depth").get<int32_t>();
  if (j.contains("durability_service_history"))
    qos::set_policy_from_text(qos::PolicyId::kDurabilityService,
                              "{history: " + j.at("durability_service_history").get<std::string>() + "}", "recording",
                              p);
  if (j.contains("durability_service_depth"))
    p.durability_service.history.depth = j.at("durability_service_depth").get<int32_t>();
}

}  // namespace

nlohmann::json policies_to_json(const qos::Policies& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& policy : qos::kPolicies) j[std::string(policy.key)] = qos::policy_text(policy.id, p);
  return j;
}

qos::Policies policies_from_json(const nlohmann::json& j) {
  qos::Policies p = qos::default_policies(qos::Role::kWriter);
  try {
    for (const auto& policy : qos::kPolicies) {
      const std::string key(policy.key);
      if (!j.contains(key)) continue;
      const auto& v = j.at(key);
      qos::set_policy_from_text(policy.id, v.is_string() ? v.get<std::string>() : v.dump(), "recording", p);
    }
    read_legacy_keys(j, p);
  } catch (const nlohmann::json::exception& e) {
    throw ToolError(std::string("qos: ") + e.what());
  } catch (const qos::ConfigError& e) {
    throw ToolError(std::string("qos: ") + e.what());
  }
  return p;
}

qos::Policies replay_writer_policies(const qos::Policies& recorded) {
  qos::Policies p = recorded;
  p.history = {qos::HistoryKind::kKeepAll, 1};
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

RecordedChannel read_channel_metadata(const std::string& topic, const std::map<std::string, std::string>& metadata) {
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
