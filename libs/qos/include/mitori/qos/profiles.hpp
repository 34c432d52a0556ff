// Named QoS profiles loaded from human-editable YAML files (qos/profiles.yaml), with optional
// deployment overrides layered on top. Every error names the file, profile, field and value.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mitori/qos/policies.hpp"

namespace mitori::qos {

// A setup error in a QoS or catalogue file; what() carries file, line, profile, field, value.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The policies a profile section sets, as the steps its entries name, applied in order; what
// no step sets inherits.
struct PolicyPatch {
  std::vector<std::function<void(Policies&)>> steps;

  // Steps of `later` run after ours, so the fields it sets replace ours.
  void merge(const PolicyPatch& later);
  void apply_to(Policies& p) const;
};

// A profile as written: shared policies plus writer- and reader-only sections.
struct ProfileSpec {
  std::string name;
  std::optional<std::string> base;  // inherit from another profile first
  PolicyPatch common;
  PolicyPatch writer;
  PolicyPatch reader;
  std::string source;  // "file:line" where it was defined, for messages
};

class ProfileSet {
 public:
  // Loads a profile file; throws ConfigError.
  static ProfileSet load(const std::filesystem::path& file);
  static ProfileSet parse(const std::string& yaml_text, const std::string& source_name);

  // Layers an override file: it may change fields of existing profiles or add new ones.
  void apply_overrides(const std::filesystem::path& file);
  void apply_overrides_text(const std::string& yaml_text, const std::string& source_name);

  bool contains(const std::string& name) const { return specs_.contains(name); }
  std::vector<std::string> names() const;

  // The resolved policies of a profile for one role; throws ConfigError on an unknown name.
  const Policies& resolve(const std::string& name, Role role) const;

 private:
  void add_specs(const std::string& yaml_text, const std::string& source_name, bool overriding);
  void resolve_all();

  std::map<std::string, ProfileSpec> specs_;
  std::map<std::string, Policies> writer_;
  std::map<std::string, Policies> reader_;
};

}  // namespace mitori::qos
