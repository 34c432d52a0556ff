// How a recording keeps each channel's QoS, partitions and type so `mitori play` can recreate
// the writer: JSON and base64 strings in the MCAP channel metadata (readable by any tool).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "mitori/mesh/dynamic.hpp"
#include "mitori/qos/policies.hpp"

namespace mitori::tools {

nlohmann::json policies_to_json(const qos::Policies& p);
// Each policy under its profile key, in the profile syntax (qos::policy_text).
// Fields missing from `j` keep the writer defaults; a malformed value throws ToolError.
qos::Policies policies_from_json(const nlohmann::json& j);

// The policies `mitori play` gives the writer of a recorded channel: the recorded ones, but
// keep-all, since none may be replaced in its history before a slow reader has it (history is
// not matched against readers), and a channel without a schema is one instance to the writer.
qos::Policies replay_writer_policies(const qos::Policies& recorded);

std::string base64_encode(const std::vector<std::byte>& data);
std::vector<std::byte> base64_decode(const std::string& text);  // throws ToolError on bad input

// Channel metadata keys.
inline constexpr const char* kMetaQos = "qos";
inline constexpr const char* kMetaPartitions = "partitions";
inline constexpr const char* kMetaTypeName = "dds_type_name";
inline constexpr const char* kMetaKeyed = "keyed";
inline constexpr const char* kMetaTypeInformation = "type_information";
inline constexpr const char* kMetaTypeMapping = "type_mapping";

std::map<std::string, std::string> channel_metadata(const qos::Policies& writer_qos,
                                                    const std::vector<std::string>& partitions,
                                                    const mesh::TypeBlobs& type);
struct RecordedChannel {
  qos::Policies policies;
  std::vector<std::string> partitions;
  mesh::TypeBlobs type;
};
// Throws ToolError naming the topic and key that is missing or malformed.
RecordedChannel read_channel_metadata(const std::string& topic, const std::map<std::string, std::string>& metadata);

}  // namespace mitori::tools
