#include "mitori/qos/policy_table.hpp"

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <sstream>
#include <vector>

#include "policy_parse.hpp"

namespace mitori::qos {
namespace {

using detail::Context;
using detail::fail;
using detail::require_scalar;

template <class T>
using Step = std::function<void(T&)>;

template <class T>
Step<T> assign(T v) {
  return [v](T& t) { t = v; };
}

// How a value reads from YAML and writes back as text. Reading gives a step rather than a
// value so that a map naming some fields leaves the others as inherited.
template <class T>
struct Codec {
  std::function<Step<T>(const Context&, const YAML::Node&)> parse;
  std::function<std::string(const T&)> text;
};

Duration parse_duration(const Context& c, const YAML::Node& n) {
  const std::string s = require_scalar(c, n).Scalar();
  if (s == "infinite" || s == "inf") return kInfinite;
  static const std::regex re(R"(^\s*([0-9]+)(\.[0-9]+)?\s*(ns|us|ms|s)?\s*$)");
  std::smatch m;
  if (!std::regex_match(s, m, re)) fail(c, n, "expected a duration such as 10ms, 1.5s, 250us or infinite");
  const std::string unit = m[3].str();
  const bool whole = !m[2].matched;
  if (unit.empty() && std::stod(m[1].str() + m[2].str()) != 0.0)
    fail(c, n, "a non-zero duration needs a unit (ns, us, ms, s)");
  const int64_t scale = unit == "s" ? 1'000'000'000 : unit == "ms" ? 1'000'000 : unit == "us" ? 1'000 : 1;
  constexpr int64_t kLargest = 9'000'000'000'000'000'000;
  // Whole numbers are exact in integers; a double would round recorded nanoseconds.
  if (whole) {
    const std::string digits = m[1].str();
    if (digits.size() > 19 || std::stoull(digits) > static_cast<uint64_t>(kLargest / scale))
      fail(c, n, "duration too large; write infinite");
    return Duration(static_cast<int64_t>(std::stoull(digits)) * scale);
  }
  const double ns = std::stod(m[1].str() + m[2].str()) * static_cast<double>(scale);
  if (ns >= static_cast<double>(kLargest)) fail(c, n, "duration too large; write infinite");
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
  if (v < min || v > max) fail(c, n, "must be between " + std::to_string(min) + " and " + std::to_string(max));
  return static_cast<int32_t>(v);
}

Codec<Duration> duration_codec() {
  return {[](const Context& c, const YAML::Node& n) { return assign(parse_duration(c, n)); },
          [](const Duration& d) { return to_string(d); }};
}

Codec<int32_t> int_codec(int32_t min, int32_t max) {
  return {[min, max](const Context& c, const YAML::Node& n) { return assign(parse_int(c, n, min, max)); },
          [](const int32_t& v) { return std::to_string(v); }};
}

Codec<int32_t> limit_codec() {
  return {[](const Context& c, const YAML::Node& n) {
            if (n.IsScalar() && n.Scalar() == "unlimited") return assign(kUnlimited);
            return assign(parse_int(c, n, 1, INT32_MAX));
          },
          [](const int32_t& v) { return v == kUnlimited ? std::string("unlimited") : std::to_string(v); }};
}

Codec<bool> bool_codec() {
  return {[](const Context& c, const YAML::Node& n) {
            const std::string s = require_scalar(c, n).Scalar();
            if (s != "true" && s != "false") fail(c, n, "expected true or false");
            return assign(s == "true");
          },
          [](const bool& v) { return std::string(v ? "true" : "false"); }};
}

template <class E, size_t N>
Codec<E> enum_codec(const EnumName<E> (&names)[N]) {
  return {[&names](const Context& c, const YAML::Node& n) {
            const std::string s = require_scalar(c, n).Scalar();
            std::string options;
            for (const auto& [name, value] : names) {
              if (s == name) return assign(value);
              options += (options.empty() ? "" : ", ") + std::string(name);
            }
            fail(c, n, "expected one of " + options);
          },
          [](const E& v) { return to_string(v); }};
}

Codec<Durability> durability_codec() {
  const Codec<Durability> names = enum_codec(kDurabilityNames);
  return {[names](const Context& c, const YAML::Node& n) {
            const Step<Durability> step = names.parse(c, n);
            Durability d{};
            step(d);
            if (c.profile_rules && (d == Durability::kTransient || d == Durability::kPersistent))
              fail(c, n,
                   "Cyclone DDS 0.10 has no durability service and stores nothing for it; use "
                   "transient_local");
            return step;
          },
          names.text};
}

// What a writer must offer for a reader's request to match (DDS 1.4 2.2.3); enums are
// declared weakest first, so "at least" is ">=".
enum class Offer { kUnmatched, kAtLeast, kAtMost, kEqual };

// One named member of `Owner`: a policy's field in Policies, or a field of a nested struct.
template <class Owner>
struct Field {
  std::string_view name;
  std::function<Step<Owner>(const Context&, const YAML::Node&)> parse;
  std::function<std::string(const Owner&)> text;
  std::function<bool(const Owner&, const Owner&)> same;
  std::function<void(const Owner&, Owner&)> copy;
  std::function<bool(const Owner& writer, const Owner& reader)> matches;  // empty: unmatched
};

template <class Owner, class M>
Field<Owner> field(std::string_view name, M Owner::*member, Codec<M> codec, Offer offer = Offer::kUnmatched) {
  Field<Owner> f;
  f.name = name;
  f.parse = [member, parse = codec.parse](const Context& c, const YAML::Node& n) -> Step<Owner> {
    return [member, step = parse(c, n)](Owner& o) { step(o.*member); };
  };
  f.text = [member, text = codec.text](const Owner& o) { return text(o.*member); };
  f.same = [member](const Owner& a, const Owner& b) { return a.*member == b.*member; };
  f.copy = [member](const Owner& from, Owner& to) { to.*member = from.*member; };
  if (offer == Offer::kEqual) f.matches = [member](const Owner& w, const Owner& r) { return w.*member == r.*member; };
  if constexpr (std::totally_ordered<M>) {
    if (offer == Offer::kAtLeast)
      f.matches = [member](const Owner& w, const Owner& r) { return w.*member >= r.*member; };
    if (offer == Offer::kAtMost)
      f.matches = [member](const Owner& w, const Owner& r) { return w.*member <= r.*member; };
  }
  return f;
}

// A map of fields, each optional; with `scalar_sets_first` a lone value sets the first
// ("reliability: reliable" for its kind).
template <class Owner>
Codec<Owner> fields_codec(std::vector<Field<Owner>> fields, bool scalar_sets_first) {
  Codec<Owner> codec;
  codec.parse = [fields, scalar_sets_first](const Context& c, const YAML::Node& n) -> Step<Owner> {
    if (scalar_sets_first && n.IsScalar()) return fields.front().parse(c, n);
    if (!n.IsMap()) fail(c, n, "expected a map of fields");
    std::vector<Step<Owner>> steps;
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const auto it = std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return f.name == key; });
      if (it == fields.end()) {
        std::string options;
        for (const auto& f : fields) options += (options.empty() ? "" : ", ") + std::string(f.name);
        fail(c.child(key), kv.first, "unknown field; expected one of " + options);
      }
      steps.push_back(it->parse(c.child(key), kv.second));
    }
    return [steps](Owner& o) {
      for (const auto& s : steps) s(o);
    };
  };
  codec.text = [fields](const Owner& o) {
    std::string out = "{";
    for (const auto& f : fields) out += (out.size() > 1 ? ", " : "") + std::string(f.name) + ": " + f.text(o);
    return out + "}";
  };
  return codec;
}

// A history is replaced as a whole: an override's depth does not keep an inherited keep_all.
Codec<History> history_codec() {
  const Codec<History> fields = fields_codec<History>({field("kind", &History::kind, enum_codec(kHistoryKindNames)),
                                                       field("depth", &History::depth, int_codec(1, INT32_MAX))},
                                                      true);
  return {[fields](const Context& c, const YAML::Node& n) {
            History h;
            fields.parse(c, n)(h);
            if (h.kind == HistoryKind::kKeepAll && n.IsMap() && n["depth"])
              fail(c.child("depth"), n["depth"], "keep_all has no depth; use resource_limits");
            return assign(h);
          },
          [fields](const History& h) {
            return h.kind == HistoryKind::kKeepAll ? std::string("keep_all") : fields.text(h);
          }};
}

Codec<ResourceLimits> resource_limits_codec() {
  return fields_codec<ResourceLimits>(
      {field("max_samples", &ResourceLimits::max_samples, limit_codec()),
       field("max_instances", &ResourceLimits::max_instances, limit_codec()),
       field("max_samples_per_instance", &ResourceLimits::max_samples_per_instance, limit_codec())},
      false);
}

Codec<DurabilityService> durability_service_codec() {
  return fields_codec<DurabilityService>(
      {field("service_cleanup_delay", &DurabilityService::service_cleanup_delay, duration_codec()),
       field("history", &DurabilityService::history, history_codec()),
       field("resource_limits", &DurabilityService::resource_limits, resource_limits_codec())},
      false);
}

// A policy: how its entry reads and prints, and the fields of Policies it holds.
struct PolicyDef {
  PolicyId id;
  Codec<Policies> codec;
  std::vector<Field<Policies>> fields;
};

// A policy held in one member of Policies.
template <class M>
PolicyDef single(PolicyId id, M Policies::*member, Codec<M> codec, Offer offer = Offer::kUnmatched) {
  Field<Policies> f = field(policy_info(id).key, member, std::move(codec), offer);
  return {id, {f.parse, f.text}, {f}};
}

// A policy of a kind and further fields, written as its kind alone or as a map.
PolicyDef with_kind(PolicyId id, std::vector<Field<Policies>> fields) {
  return {id, fields_codec(fields, true), fields};
}

const std::vector<PolicyDef>& definitions() {
  static const std::vector<PolicyDef> table = [] {
    using P = Policies;
    std::vector<PolicyDef> t;
    t.push_back(with_kind(PolicyId::kReliability,
                          {field("kind", &P::reliability, enum_codec(kReliabilityNames), Offer::kAtLeast),
                           field("max_blocking_time", &P::max_blocking_time, duration_codec())}));
    t.push_back(single(PolicyId::kHistory, &P::history, history_codec()));
    t.push_back(single(PolicyId::kDurability, &P::durability, durability_codec(), Offer::kAtLeast));
    t.push_back(single(PolicyId::kDurabilityService, &P::durability_service, durability_service_codec()));
    t.push_back(single(PolicyId::kDeadline, &P::deadline, duration_codec(), Offer::kAtMost));
    t.push_back(single(PolicyId::kLatencyBudget, &P::latency_budget, duration_codec(), Offer::kAtMost));
    t.push_back(single(PolicyId::kLifespan, &P::lifespan, duration_codec()));
    t.push_back(with_kind(PolicyId::kLiveliness,
                          {field("kind", &P::liveliness, enum_codec(kLivelinessNames), Offer::kAtLeast),
                           field("lease_duration", &P::lease_duration, duration_codec(), Offer::kAtMost)}));
    t.push_back(single(PolicyId::kOwnership, &P::ownership, enum_codec(kOwnershipNames), Offer::kEqual));
    t.push_back(single(PolicyId::kOwnershipStrength, &P::ownership_strength, int_codec(INT32_MIN, INT32_MAX)));
    t.push_back(single(PolicyId::kResourceLimits, &P::resource_limits, resource_limits_codec()));
    t.push_back(single(PolicyId::kTransportPriority, &P::transport_priority, int_codec(INT32_MIN, INT32_MAX)));
    t.push_back(single(PolicyId::kDestinationOrder, &P::destination_order, enum_codec(kDestinationOrderNames),
                       Offer::kAtLeast));
    t.push_back(single(PolicyId::kWriterDataLifecycle, &P::autodispose_unregistered_instances, bool_codec()));
    for (size_t i = 0; i < t.size(); ++i) {
      if (t.size() != kPolicies.size() || t[i].id != kPolicies[i].id) {
        std::fprintf(stderr, "mitori::qos: the policy definitions are not those of kPolicies, in order\n");
        std::abort();
      }
    }
    return t;
  }();
  return table;
}

const PolicyDef& definition(PolicyId id) { return definitions()[static_cast<size_t>(id)]; }

}  // namespace

namespace detail {

PolicyStep parse_policy(PolicyId id, const Context& c, const YAML::Node& n) { return definition(id).codec.parse(c, n); }

const PolicyInfo* find_policy(std::string_view key) {
  const auto it = std::find_if(kPolicies.begin(), kPolicies.end(), [&](const auto& p) { return p.key == key; });
  return it == kPolicies.end() ? nullptr : &*it;
}

}  // namespace detail

std::string policy_text(PolicyId id, const Policies& p) { return definition(id).codec.text(p); }

void set_policy_from_text(PolicyId id, const std::string& text, const std::string& source, Policies& p) {
  const std::string key(policy_info(id).key);
  const Context c{source, "", key, false};
  detail::parse_policy(id, c, detail::parse_yaml(text, source + " (" + key + ")"))(p);
}

bool same_policy(PolicyId id, const Policies& a, const Policies& b) {
  const auto& fields = definition(id).fields;
  return std::all_of(fields.begin(), fields.end(), [&](const auto& f) { return f.same(a, b); });
}

void copy_policy(PolicyId id, const Policies& from, Policies& to) {
  for (const auto& f : definition(id).fields) f.copy(from, to);
}

std::vector<Incompatibility> incompatibilities(const Policies& w, const Policies& r) {
  std::vector<Incompatibility> out;
  for (const auto& def : definitions()) {
    const std::string key(policy_info(def.id).key);
    for (size_t i = 0; i < def.fields.size(); ++i) {
      const auto& f = def.fields[i];
      if (!f.matches || f.matches(w, r)) continue;
      // A policy's kind is reported under the policy's name, as DDS names it.
      out.push_back({i == 0 ? key : key + "." + std::string(f.name), f.text(w), f.text(r)});
    }
  }
  return out;
}

std::string describe(const Policies& p) {
  std::ostringstream os;
  for (const auto& info : kPolicies) os << info.key << ": " << policy_text(info.id, p) << "\n";
  return os.str();
}

}  // namespace mitori::qos
