#include "mitori/qos/profiles.hpp"

#include <cmath>
#include <functional>
#include <regex>
#include <set>
#include <utility>

#include "yaml_errors.hpp"

namespace mitori::qos {

using detail::Context;
using detail::fail;

void ResourceLimitsPatch::merge(const ResourceLimitsPatch& later) {
  if (later.max_samples) max_samples = later.max_samples;
  if (later.max_instances) max_instances = later.max_instances;
  if (later.max_samples_per_instance) max_samples_per_instance = later.max_samples_per_instance;
}

void ResourceLimitsPatch::apply_to(ResourceLimits& r) const {
  if (max_samples) r.max_samples = *max_samples;
  if (max_instances) r.max_instances = *max_instances;
  if (max_samples_per_instance) r.max_samples_per_instance = *max_samples_per_instance;
}

void DurabilityServicePatch::merge(const DurabilityServicePatch& later) {
  if (later.service_cleanup_delay) service_cleanup_delay = later.service_cleanup_delay;
  if (later.history) history = later.history;
  resource_limits.merge(later.resource_limits);
}

void DurabilityServicePatch::apply_to(DurabilityService& d) const {
  if (service_cleanup_delay) d.service_cleanup_delay = *service_cleanup_delay;
  if (history) d.history = *history;
  resource_limits.apply_to(d.resource_limits);
}

void PolicyPatch::merge(const PolicyPatch& later) {
  auto take = [](auto& mine, const auto& theirs) {
    if (theirs) mine = theirs;
  };
  take(reliability, later.reliability);
  take(max_blocking_time, later.max_blocking_time);
  take(history, later.history);
  take(durability, later.durability);
  durability_service.merge(later.durability_service);
  take(deadline, later.deadline);
  take(latency_budget, later.latency_budget);
  take(lifespan, later.lifespan);
  take(liveliness, later.liveliness);
  take(lease_duration, later.lease_duration);
  take(ownership, later.ownership);
  take(ownership_strength, later.ownership_strength);
  resource_limits.merge(later.resource_limits);
  take(transport_priority, later.transport_priority);
  take(destination_order, later.destination_order);
  take(autodispose_unregistered_instances, later.autodispose_unregistered_instances);
}

void PolicyPatch::apply_to(Policies& p) const {
  auto put = [](auto& field, const auto& value) {
    if (value) field = *value;
  };
  put(p.reliability, reliability);
  put(p.max_blocking_time, max_blocking_time);
  put(p.history, history);
  put(p.durability, durability);
  durability_service.apply_to(p.durability_service);
  put(p.deadline, deadline);
  put(p.latency_budget, latency_budget);
  put(p.lifespan, lifespan);
  put(p.liveliness, liveliness);
  put(p.lease_duration, lease_duration);
  put(p.ownership, ownership);
  put(p.ownership_strength, ownership_strength);
  resource_limits.apply_to(p.resource_limits);
  put(p.transport_priority, transport_priority);
  put(p.destination_order, destination_order);
  put(p.autodispose_unregistered_instances, autodispose_unregistered_instances);
}

namespace {

const YAML::Node& require_scalar(const Context& c, const YAML::Node& n) {
  if (!n.IsScalar()) fail(c, n, "expected a single value");
  return n;
}

Duration parse_duration(const Context& c, const YAML::Node& n) {
  const std::string s = require_scalar(c, n).Scalar();
  if (s == "infinite" || s == "inf") return kInfinite;
  static const std::regex re(R"(^\s*([0-9]+(?:\.[0-9]+)?)\s*(ns|us|ms|s)?\s*$)");
  std::smatch m;
  if (!std::regex_match(s, m, re))
    fail(c, n, "expected a duration such as 10ms, 1.5s, 250us or infinite");
  const double value = std::stod(m[1].str());
  const std::string unit = m[2].str();
  if (unit.empty() && value != 0.0) fail(c, n, "a non-zero duration needs a unit (ns, us, ms, s)");
  const double scale = unit == "s" ? 1e9 : unit == "ms" ? 1e6 : unit == "us" ? 1e3 : 1.0;
  const double ns = value * scale;
  if (ns >= 9.0e18) fail(c, n, "duration too large; write infinite");
  return Duration(static_cast<int64_t>(std::llround(ns)));
}

int32_t parse_int(const Context& c, const YAML::Node& n, int32_t min, int32_t max) {
  const std::string s = require_scalar(c, n).Scalar();
  static const std::regex re(R"(^-?[0-9]+$)");
  if (!std::regex_match(s, re)) fail(c, n, "expected an integer");
  long long v = 0;
  try {
    v = std::stoll(s);
  } catch (const std::exception&) {
    fail(c, n, "integer out of range");
  }
  if (v < min || v > max)
    fail(c, n, "must be between " + std::to_string(min) + " and " + std::to_string(max));
  return static_cast<int32_t>(v);
}

int32_t parse_limit(const Context& c, const YAML::Node& n) {
  if (n.IsScalar() && n.Scalar() == "unlimited") return kUnlimited;
  return parse_int(c, n, 1, INT32_MAX);
}

bool parse_bool(const Context& c, const YAML::Node& n) {
  const std::string s = require_scalar(c, n).Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  fail(c, n, "expected true or false");
}

template <class E>
E parse_enum(const Context& c, const YAML::Node& n,
             std::initializer_list<std::pair<const char*, E>> table) {
  const std::string s = require_scalar(c, n).Scalar();
  std::string options;
  for (const auto& [name, value] : table) {
    if (s == name) return value;
    options += options.empty() ? name : std::string(", ") + name;
  }
  fail(c, n, "expected one of " + options);
}

Reliability parse_reliability_kind(const Context& c, const YAML::Node& n) {
  return parse_enum<Reliability>(
      c, n, {{"best_effort", Reliability::kBestEffort}, {"reliable", Reliability::kReliable}});
}

HistoryKind parse_history_kind(const Context& c, const YAML::Node& n) {
  return parse_enum<HistoryKind>(
      c, n, {{"keep_last", HistoryKind::kKeepLast}, {"keep_all", HistoryKind::kKeepAll}});
}

Liveliness parse_liveliness_kind(const Context& c, const YAML::Node& n) {
  return parse_enum<Liveliness>(c, n,
                                {{"automatic", Liveliness::kAutomatic},
                                 {"manual_by_participant", Liveliness::kManualByParticipant},
                                 {"manual_by_topic", Liveliness::kManualByTopic}});
}

// Calls `on_field(key, value)` for each entry of a map, rejecting keys not in `allowed`.
void for_each_field(const Context& c, const YAML::Node& map, const std::set<std::string>& allowed,
                    const std::function<void(const std::string&, const YAML::Node&)>& on_field) {
  if (!map.IsMap()) fail(c, map, "expected a map of fields");
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (!allowed.contains(key)) {
      std::string options;
      for (const auto& a : allowed) options += options.empty() ? a : ", " + a;
      fail(c.child(key), kv.first, "unknown field; expected one of " + options);
    }
    on_field(key, kv.second);
  }
}

History parse_history(const Context& c, const YAML::Node& n) {
  History h;
  if (n.IsScalar()) {
    h.kind = parse_history_kind(c, n);
    return h;
  }
  bool has_depth = false;
  for_each_field(c, n, {"kind", "depth"}, [&](const std::string& key, const YAML::Node& v) {
    if (key == "kind") h.kind = parse_history_kind(c.child(key), v);
    if (key == "depth") {
      h.depth = parse_int(c.child(key), v, 1, INT32_MAX);
      has_depth = true;
    }
  });
  if (h.kind == HistoryKind::kKeepAll && has_depth)
    fail(c.child("depth"), n["depth"], "keep_all has no depth; use resource_limits");
  return h;
}

ResourceLimitsPatch parse_resource_limits(const Context& c, const YAML::Node& n) {
  ResourceLimitsPatch r;
  for_each_field(c, n, {"max_samples", "max_instances", "max_samples_per_instance"},
                 [&](const std::string& key, const YAML::Node& v) {
                   const int32_t value = parse_limit(c.child(key), v);
                   if (key == "max_samples") r.max_samples = value;
                   if (key == "max_instances") r.max_instances = value;
                   if (key == "max_samples_per_instance") r.max_samples_per_instance = value;
                 });
  return r;
}

// Policies Cyclone applies to writers only (durability_service is not in its reader QoS mask).
const std::set<std::string> kWriterOnly = {"lifespan", "ownership_strength", "transport_priority",
                                           "autodispose_unregistered_instances",
                                           "durability_service"};

const std::set<std::string> kPolicyFields = {
    "reliability",        "history",         "durability",
    "durability_service", "deadline",        "latency_budget",
    "lifespan",           "liveliness",      "ownership",
    "ownership_strength", "resource_limits", "transport_priority",
    "destination_order",  "autodispose_unregistered_instances"};

void parse_policy(const Context& c, const std::string& key, const YAML::Node& v, PolicyPatch& p) {
  if (key == "reliability") {
    if (v.IsScalar()) {
      p.reliability = parse_reliability_kind(c, v);
    } else {
      for_each_field(c, v, {"kind", "max_blocking_time"},
                     [&](const std::string& k, const YAML::Node& x) {
                       if (k == "kind") p.reliability = parse_reliability_kind(c.child(k), x);
                       if (k == "max_blocking_time")
                         p.max_blocking_time = parse_duration(c.child(k), x);
                     });
    }
  } else if (key == "history") {
    p.history = parse_history(c, v);
  } else if (key == "durability") {
    const std::string s = v.IsScalar() ? v.Scalar() : "";
    if (s == "transient" || s == "persistent")
      fail(c, v, "Cyclone DDS 0.10 has no durability service and stores nothing for it; use "
                 "transient_local");
    p.durability = parse_enum<Durability>(
        c, v, {{"volatile", Durability::kVolatile}, {"transient_local", Durability::kTransientLocal}});
  } else if (key == "durability_service") {
    DurabilityServicePatch& ds = p.durability_service;
    for_each_field(c, v, {"service_cleanup_delay", "history", "resource_limits"},
                   [&](const std::string& k, const YAML::Node& x) {
                     if (k == "service_cleanup_delay")
                       ds.service_cleanup_delay = parse_duration(c.child(k), x);
                     if (k == "history") ds.history = parse_history(c.child(k), x);
                     if (k == "resource_limits")
                       ds.resource_limits.merge(parse_resource_limits(c.child(k), x));
                   });
  } else if (key == "deadline") {
    p.deadline = parse_duration(c, v);
  } else if (key == "latency_budget") {
    p.latency_budget = parse_duration(c, v);
  } else if (key == "lifespan") {
    p.lifespan = parse_duration(c, v);
  } else if (key == "liveliness") {
    if (v.IsScalar()) {
      p.liveliness = parse_liveliness_kind(c, v);
    } else {
      for_each_field(c, v, {"kind", "lease_duration"}, [&](const std::string& k, const YAML::Node& x) {
        if (k == "kind") p.liveliness = parse_liveliness_kind(c.child(k), x);
        if (k == "lease_duration") p.lease_duration = parse_duration(c.child(k), x);
      });
    }
  } else if (key == "ownership") {
    p.ownership = parse_enum<Ownership>(
        c, v, {{"shared", Ownership::kShared}, {"exclusive", Ownership::kExclusive}});
  } else if (key == "ownership_strength") {
    p.ownership_strength = parse_int(c, v, INT32_MIN, INT32_MAX);
  } else if (key == "resource_limits") {
    p.resource_limits.merge(parse_resource_limits(c, v));
  } else if (key == "transport_priority") {
    p.transport_priority = parse_int(c, v, INT32_MIN, INT32_MAX);
  } else if (key == "destination_order") {
    p.destination_order = parse_enum<DestinationOrder>(
        c, v,
        {{"by_reception_timestamp", DestinationOrder::kByReceptionTimestamp},
         {"by_source_timestamp", DestinationOrder::kBySourceTimestamp}});
  } else if (key == "autodispose_unregistered_instances") {
    p.autodispose_unregistered_instances = parse_bool(c, v);
  }
}

PolicyPatch parse_section(const Context& c, const YAML::Node& n, Role role) {
  PolicyPatch patch;
  std::set<std::string> allowed = kPolicyFields;
  if (role == Role::kReader) {
    for (const auto& w : kWriterOnly) allowed.erase(w);
  }
  if (!n.IsMap()) fail(c, n, "expected a map of policies");
  for (const auto& kv : n) {
    const std::string key = kv.first.Scalar();
    if (role == Role::kReader && kWriterOnly.contains(key))
      fail(c.child(key), kv.second,
           "is a writer policy (Cyclone ignores it on readers); move it to the writer section");
    if (!allowed.contains(key)) fail(c.child(key), kv.first, "unknown policy");
    parse_policy(c.child(key), key, kv.second, patch);
  }
  return patch;
}

ProfileSpec parse_profile(const std::string& source, const std::string& name, const YAML::Node& n) {
  const Context c{source, "profile '" + name + "'", ""};
  if (!n.IsMap()) fail(c, n, "a profile must be a map of policies");
  ProfileSpec spec;
  spec.name = name;
  spec.source = detail::location(c, n);
  for (const auto& kv : n) {
    const std::string key = kv.first.Scalar();
    if (key == "base") {
      spec.base = require_scalar(c.child(key), kv.second).Scalar();
    } else if (key == "description") {
      require_scalar(c.child(key), kv.second);
    } else if (key == "writer") {
      spec.writer = parse_section(c.child(key), kv.second, Role::kWriter);
    } else if (key == "reader") {
      spec.reader = parse_section(c.child(key), kv.second, Role::kReader);
    } else if (kPolicyFields.contains(key)) {
      parse_policy(c.child(key), key, kv.second, spec.common);
    } else {
      fail(c.child(key), kv.first,
           "unknown policy (a profile holds QoS policies, base, description, writer, reader)");
    }
  }
  return spec;
}

void check_consistent(const ProfileSpec& spec, Role role, const Policies& p) {
  const std::string where = spec.source + ": profile '" + spec.name + "' (" +
                            (role == Role::kWriter ? "writer" : "reader") + "): ";
  const auto& rl = p.resource_limits;
  if (p.history.kind == HistoryKind::kKeepLast && rl.max_samples_per_instance != kUnlimited &&
      p.history.depth > rl.max_samples_per_instance)
    throw ConfigError(where + "history.depth " + std::to_string(p.history.depth) +
                      " exceeds resource_limits.max_samples_per_instance " +
                      std::to_string(rl.max_samples_per_instance));
  if (rl.max_samples != kUnlimited && rl.max_samples_per_instance != kUnlimited &&
      rl.max_samples < rl.max_samples_per_instance)
    throw ConfigError(where + "resource_limits.max_samples " + std::to_string(rl.max_samples) +
                      " is below max_samples_per_instance " +
                      std::to_string(rl.max_samples_per_instance));
  const auto& ds = p.durability_service;
  if (role == Role::kWriter && ds.history.kind == HistoryKind::kKeepLast &&
      ds.resource_limits.max_samples_per_instance != kUnlimited &&
      ds.history.depth > ds.resource_limits.max_samples_per_instance)
    throw ConfigError(where + "durability_service.history.depth " + std::to_string(ds.history.depth) +
                      " exceeds durability_service.resource_limits.max_samples_per_instance " +
                      std::to_string(ds.resource_limits.max_samples_per_instance));
  if (p.liveliness != Liveliness::kAutomatic && p.lease_duration == kInfinite)
    throw ConfigError(where + "liveliness " + to_string(p.liveliness) +
                      " with an infinite lease_duration is never checked; give a lease");
}

}  // namespace

ProfileSet ProfileSet::load(const std::filesystem::path& file) {
  return parse(detail::read_file(file.string(), "QoS profile"), file.string());
}

ProfileSet ProfileSet::parse(const std::string& yaml_text, const std::string& source_name) {
  ProfileSet set;
  set.add_specs(yaml_text, source_name, false);
  set.resolve_all();
  return set;
}

void ProfileSet::apply_overrides(const std::filesystem::path& file) {
  apply_overrides_text(detail::read_file(file.string(), "QoS override"), file.string());
}

void ProfileSet::apply_overrides_text(const std::string& yaml_text,
                                      const std::string& source_name) {
  add_specs(yaml_text, source_name, true);
  resolve_all();
}

void ProfileSet::add_specs(const std::string& yaml_text, const std::string& source_name,
                           bool overriding) {
  const YAML::Node root = detail::parse_yaml(yaml_text, source_name);
  const Context top{source_name, "", ""};
  if (!root.IsMap()) fail(top, root, "a QoS file is a map with a 'profiles' entry");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key != "profiles" && key != "version")
      fail(top.child(key), kv.first, "unknown top-level entry; expected profiles");
  }
  const YAML::Node profiles = root["profiles"];
  if (!profiles || !profiles.IsMap()) fail(top.child("profiles"), profiles, "expected a map of profiles");
  for (const auto& kv : profiles) {
    ProfileSpec spec = parse_profile(source_name, kv.first.Scalar(), kv.second);
    auto it = specs_.find(spec.name);
    if (it == specs_.end()) {
      specs_.emplace(spec.name, std::move(spec));
    } else if (!overriding) {
      fail({source_name, "profile '" + spec.name + "'", ""}, kv.first,
           "defined twice (first at " + it->second.source + ")");
    } else {
      ProfileSpec& base = it->second;
      if (spec.base) base.base = spec.base;
      base.common.merge(spec.common);
      base.writer.merge(spec.writer);
      base.reader.merge(spec.reader);
      base.source += ", overridden at " + spec.source;
    }
  }
}

void ProfileSet::resolve_all() {
  std::map<std::string, Policies> writer;
  std::map<std::string, Policies> reader;
  // Applies a profile's base chain first, then the profile itself, for one role.
  std::function<void(const ProfileSpec&, Role, Policies&, std::vector<std::string>&)> apply =
      [&](const ProfileSpec& spec, Role role, Policies& out, std::vector<std::string>& chain) {
        for (const auto& seen : chain) {
          if (seen == spec.name) {
            std::string cycle;
            for (const auto& s : chain) cycle += s + " -> ";
            throw ConfigError(spec.source + ": profile '" + spec.name + "', field 'base': " +
                              "inheritance cycle " + cycle + spec.name);
          }
        }
        chain.push_back(spec.name);
        if (spec.base) {
          auto it = specs_.find(*spec.base);
          if (it == specs_.end())
            throw ConfigError(spec.source + ": profile '" + spec.name + "', field 'base', value '" +
                              *spec.base + "': no such profile");
          apply(it->second, role, out, chain);
        }
        spec.common.apply_to(out);
        (role == Role::kWriter ? spec.writer : spec.reader).apply_to(out);
      };
  for (const auto& [name, spec] : specs_) {
    for (Role role : {Role::kWriter, Role::kReader}) {
      Policies p = default_policies(role);
      std::vector<std::string> chain;
      apply(spec, role, p, chain);
      if (role == Role::kReader) {
        // Writer-only policies from the shared section do not apply to readers.
        const Policies defaults = default_policies(Role::kReader);
        p.lifespan = defaults.lifespan;
        p.ownership_strength = defaults.ownership_strength;
        p.transport_priority = defaults.transport_priority;
        p.autodispose_unregistered_instances = defaults.autodispose_unregistered_instances;
        p.durability_service = defaults.durability_service;
      }
      check_consistent(spec, role, p);
      (role == Role::kWriter ? writer : reader)[name] = p;
    }
  }
  writer_ = std::move(writer);
  reader_ = std::move(reader);
}

std::vector<std::string> ProfileSet::names() const {
  std::vector<std::string> out;
  for (const auto& [name, spec] : specs_) out.push_back(name);
  return out;
}

const Policies& ProfileSet::resolve(const std::string& name, Role role) const {
  const auto& table = role == Role::kWriter ? writer_ : reader_;
  auto it = table.find(name);
  if (it == table.end()) {
    std::string known;
    for (const auto& [n, p] : table) known += known.empty() ? n : ", " + n;
    throw ConfigError("unknown QoS profile '" + name + "' (known: " + known + ")");
  }
  return it->second;
}

}  // namespace mitori::qos
