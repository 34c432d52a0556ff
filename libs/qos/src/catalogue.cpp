#include "mitori/qos/catalogue.hpp"

#include <regex>

#include "yaml_errors.hpp"

namespace mitori::qos {

using detail::Context;
using detail::fail;

Catalogue Catalogue::load(const std::filesystem::path& file, const ProfileSet& profiles) {
  return parse(detail::read_file(file.string(), "topic catalogue"), file.string(), profiles);
}

Catalogue Catalogue::parse(const std::string& yaml_text, const std::string& source_name, const ProfileSet& profiles) {
  const YAML::Node root = detail::parse_yaml(yaml_text, source_name);
  const Context top{source_name, "", ""};
  if (!root.IsMap() || !root["topics"] || !root["topics"].IsMap())
    fail(top.child("topics"), root["topics"], "a catalogue is a map with a 'topics' map");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key != "topics" && key != "version") fail(top.child(key), kv.first, "unknown top-level entry; expected topics");
  }
  // DDS topic names: letters, digits, '_' and '/', not starting with a digit or '/'.
  static const std::regex name_re(R"(^[A-Za-z_][A-Za-z0-9_/]*$)");
  static const std::regex type_re(R"(^[A-Za-z_][A-Za-z0-9_]*(::[A-Za-z_][A-Za-z0-9_]*)+$)");
  Catalogue cat;
  cat.source_ = source_name;
  for (const auto& kv : root["topics"]) {
    TopicEntry e;
    e.name = kv.first.Scalar();
    const Context c{source_name, "topic '" + e.name + "'", ""};
    if (!std::regex_match(e.name, name_re)) fail(c, kv.first, "not a valid topic name (letters, digits, _ and /)");
    if (!kv.second.IsMap()) fail(c, kv.second, "expected a map with type and profile");
    bool has_type = false;
    bool has_profile = false;
    bool has_kind = false;
    for (const auto& f : kv.second) {
      const std::string key = f.first.Scalar();
      const Context fc = c.child(key);
      if (!f.second.IsScalar()) fail(fc, f.second, "expected a single value");
      const std::string value = f.second.Scalar();
      if (key == "type") {
        if (!std::regex_match(value, type_re))
          fail(fc, f.second, "expected a scoped IDL type name such as mitori::sensing::DepthFrame");
        e.type_name = value;
        has_type = true;
      } else if (key == "profile") {
        if (!profiles.contains(value)) {
          std::string known;
          for (const auto& n : profiles.names()) known += known.empty() ? n : ", " + n;
          fail(fc, f.second, "no such QoS profile (known: " + known + ")");
        }
        e.profile = value;
        has_profile = true;
      } else if (key == "kind") {
        if (value == "stream")
          e.kind = TopicKind::kStream;
        else if (value == "state")
          e.kind = TopicKind::kState;
        else if (value == "event")
          e.kind = TopicKind::kEvent;
        else
          fail(fc, f.second, "expected stream, state or event");
        has_kind = true;
      } else if (key == "description") {
        e.description = value;
      } else {
        fail(fc, f.first, "unknown field; expected type, profile, kind, description");
      }
    }
    if (!has_type) fail(c.child("type"), kv.second, "missing");
    if (!has_profile) fail(c.child("profile"), kv.second, "missing");
    if (!has_kind) fail(c.child("kind"), kv.second, "missing (stream, state or event)");
    if (cat.topics_.contains(e.name)) fail(c, kv.first, "listed twice");
    cat.topics_.emplace(e.name, std::move(e));
  }
  return cat;
}

const char* to_string(TopicKind kind) {
  switch (kind) {
    case TopicKind::kStream: return "stream";
    case TopicKind::kState: return "state";
    case TopicKind::kEvent: return "event";
  }
  return "?";
}

bool sequence_gaps_are_loss(const TopicEntry* topic) { return topic == nullptr || topic->kind != TopicKind::kState; }

const TopicEntry* Catalogue::find(const std::string& name) const {
  auto it = topics_.find(name);
  return it == topics_.end() ? nullptr : &it->second;
}

const TopicEntry& Catalogue::topic(const std::string& name) const {
  if (const auto* e = find(name)) return *e;
  throw ConfigError(source_ + ": topic '" + name + "' is not in the catalogue");
}

QosConfig QosConfig::load(const std::filesystem::path& qos_dir, const std::filesystem::path& overrides) {
  ProfileSet profiles = ProfileSet::load(qos_dir / "profiles.yaml");
  if (!overrides.empty()) profiles.apply_overrides(overrides);
  Catalogue catalogue = Catalogue::load(qos_dir / "topics.yaml", profiles);
  return {std::move(profiles), std::move(catalogue)};
}

}  // namespace mitori::qos
