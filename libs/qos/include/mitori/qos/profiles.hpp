// Named QoS profiles loaded from human-editable YAML files (qos/profiles.yaml), with optional
// deployment overrides layered on top. Every error names the file, profile, field and value.
#pragma once

#include <filesystem>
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

// The limits a profile section sets, field by field: an override of one limit keeps the
// others.
struct ResourceLimitsPatch {
  std::optional<int32_t> max_samples;
  std::optional<int32_t> max_instances;
  std::optional<int32_t> max_samples_per_instance;
  void merge(const ResourceLimitsPatch& later);
  void apply_to(ResourceLimits& r) const;
};

struct DurabilityServicePatch {
  std::optional<Duration> service_cleanup_delay;
  std::optional<History> history;
  ResourceLimitsPatch resource_limits;
  void merge(const DurabilityServicePatch& later);
  void apply_to(DurabilityService& d) const;
};

// The policies a profile section sets; unset fields inherit.
struct PolicyPatch {
  std::optional<Reliability> reliability;
  std::optional<Duration> max_blocking_time;
  std::optional<History> history;
  std::optional<Durability> durability;
  DurabilityServicePatch durability_service;
  std::optional<Duration> deadline;
  std::optional<Duration> latency_budget;
  std::optional<Duration> lifespan;
  std::optional<Liveliness> liveliness;
  std::optional<Duration> lease_duration;
  std::optional<Ownership> ownership;
  std::optional<int32_t> ownership_strength;
  ResourceLimitsPatch resource_limits;
  std::optional<int32_t> transport_priority;
  std::optional<DestinationOrder> destination_order;
  std::optional<bool> autodispose_unregistered_instances;

  // Fields set in `later` replace ours.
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
  std::string source;               // "file:line" where it was defined, for messages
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
