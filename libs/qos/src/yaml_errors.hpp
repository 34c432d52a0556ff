// Error reporting shared by the QoS and catalogue loaders: every message names the file and
// line, the profile or topic, the field and the offending value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "mitori/qos/profiles.hpp"

namespace mitori::qos::detail {

// Where in a file we are: "file", the owner ("profile 'x'" or "topic 'y'") and a field path.
struct Context {
  std::string source;
  std::string owner;
  std::string field;
  // A profile is held to what Cyclone can honour; a recording keeps whatever a writer had.
  bool profile_rules = true;

  Context child(const std::string& name) const {
    return {source, owner, field.empty() ? name : field + "." + name, profile_rules};
  }
};

inline std::string node_text(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

inline std::string location(const Context& c, const YAML::Node& n) {
  std::string where = c.source;
  if (n.IsDefined() && n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1);
  return where;
}

[[noreturn]] inline void fail(const Context& c, const YAML::Node& n, const std::string& why) {
  std::string msg = location(c, n) + ": ";
  if (!c.owner.empty()) msg += c.owner + ", ";
  if (!c.field.empty()) msg += "field '" + c.field + "', ";
  msg += "value '" + node_text(n) + "': " + why;
  throw ConfigError(msg);
}

inline const YAML::Node& require_scalar(const Context& c, const YAML::Node& n) {
  if (!n.IsScalar()) fail(c, n, "expected a single value");
  return n;
}

// Parses text or a file, turning yaml-cpp's syntax errors into ConfigError with the file.
inline YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
}

std::string read_file(const std::string& path, const std::string& what);

}  // namespace mitori::qos::detail
