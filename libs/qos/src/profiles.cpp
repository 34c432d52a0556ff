#include "mitori/qos/profiles.hpp"

#include <functional>
#include <utility>

#include "policy_parse.hpp"
#include "yaml_errors.hpp"

namespace mitori::qos {

using detail::Context;
using detail::fail;
using detail::require_scalar;

void PolicyPatch::merge(const PolicyPatch& later) { steps.insert(steps.end(), later.steps.begin(), later.steps.end()); }

void PolicyPatch::apply_to(Policies& p) const {
  for (const auto& step : steps) step(p);
}

namespace {

PolicyPatch parse_section(const Context& c, const YAML::Node& n, Role role) {
  PolicyPatch patch;
  if (!n.IsMap()) fail(c, n, "expected a map of policies");
  for (const auto& kv : n) {
    const std::string key = kv.first.Scalar();
    const PolicyInfo* policy = detail::find_policy(key);
    if (policy == nullptr) fail(c.child(key), kv.first, "unknown policy");
    if (!applies_to(*policy, role))
      fail(c.child(key), kv.second,
           "is a writer policy (Cyclone ignores it on readers); move it to the writer section");
    patch.steps.push_back(detail::parse_policy(policy->id, c.child(key), kv.second));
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
    } else if (const PolicyInfo* policy = detail::find_policy(key)) {
      spec.common.steps.push_back(detail::parse_policy(policy->id, c.child(key), kv.second));
    } else {
      fail(c.child(key), kv.first, "unknown policy (a profile holds QoS policies, base, description, writer, reader)");
    }
  }
  return spec;
}

void check_consistent(const ProfileSpec& spec, Role role, const Policies& p) {
  const std::string where =
      spec.source + ": profile '" + spec.name + "' (" + (role == Role::kWriter ? "writer" : "reader") + "): ";
  const auto& rl = p.resource_limits;
  if (p.history.kind == HistoryKind::kKeepLast && rl.max_samples_per_instance != kUnlimited &&
      p.history.depth > rl.max_samples_per_instance)
    throw ConfigError(where + "history.depth " + std::to_string(p.history.depth) +
                      " exceeds resource_limits.max_samples_per_instance " +
                      std::to_string(rl.max_samples_per_instance));
  if (rl.max_samples != kUnlimited && rl.max_samples_per_instance != kUnlimited &&
      rl.max_samples < rl.max_samples_per_instance)
    throw ConfigError(where + "resource_limits.max_samples " + std::to_string(rl.max_samples) +
                      " is below max_samples_per_instance " + std::to_string(rl.max_samples_per_instance));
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

void ProfileSet::apply_overrides_text(const std::string& yaml_text, const std::string& source_name) {
  add_specs(yaml_text, source_name, true);
  resolve_all();
}

void ProfileSet::add_specs(const std::string& yaml_text, const std::string& source_name, bool overriding) {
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
            throw ConfigError(spec.source + ": profile '" + spec.name + "', field 'base': " + "inheritance cycle " +
                              cycle + spec.name);
          }
        }
        chain.push_back(spec.name);
        if (spec.base) {
          auto it = specs_.find(*spec.base);
          if (it == specs_.end())
            throw ConfigError(spec.source + ": profile '" + spec.name + "', field 'base', value '" + *spec.base +
                              "': no such profile");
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
        for (const auto& policy : kPolicies)
          if (!applies_to(policy, role)) copy_policy(policy.id, defaults, p);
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
