#include "mitori/qos/policies.hpp"

#include <sstream>

namespace mitori::qos {

Policies default_policies(Role role) {
  Policies p;
  // DDS 1.4 table 2.x: writers default to reliable, readers to best effort.
  p.reliability = role == Role::kWriter ? Reliability::kReliable : Reliability::kBestEffort;
  return p;
}

std::string to_string(Duration d) {
  if (d == kInfinite) return "infinite";
  const auto ns = d.count();
  std::ostringstream os;
  if (ns % 1'000'000'000 == 0) {
    os << ns / 1'000'000'000 << "s";
  } else if (ns % 1'000'000 == 0) {
    os << ns / 1'000'000 << "ms";
  } else if (ns % 1'000 == 0) {
    os << ns / 1'000 << "us";
  } else {
    os << ns << "ns";
  }
  return os.str();
}

std::string to_string(Reliability v) {
  return v == Reliability::kReliable ? "reliable" : "best_effort";
}
std::string to_string(HistoryKind v) { return v == HistoryKind::kKeepAll ? "keep_all" : "keep_last"; }
std::string to_string(Durability v) {
  switch (v) {
    case Durability::kVolatile: return "volatile";
    case Durability::kTransientLocal: return "transient_local";
    case Durability::kTransient: return "transient";
    case Durability::kPersistent: return "persistent";
  }
  return "?";
}
std::string to_string(Liveliness v) {
  switch (v) {
    case Liveliness::kAutomatic: return "automatic";
    case Liveliness::kManualByParticipant: return "manual_by_participant";
    case Liveliness::kManualByTopic: return "manual_by_topic";
  }
  return "?";
}
std::string to_string(Ownership v) { return v == Ownership::kExclusive ? "exclusive" : "shared"; }
std::string to_string(DestinationOrder v) {
  return v == DestinationOrder::kBySourceTimestamp ? "by_source_timestamp"
                                                   : "by_reception_timestamp";
}

namespace {

std::string history_text(const History& h) {
  return h.kind == HistoryKind::kKeepAll ? "keep_all" : "keep_last " + std::to_string(h.depth);
}

std::string limit_text(int32_t v) { return v == kUnlimited ? "unlimited" : std::to_string(v); }

}  // namespace

std::vector<Incompatibility> incompatibilities(const Policies& w, const Policies& r) {
  // The requested/offered rules of DDS 1.4 2.2.3: the writer must offer at least what the
  // reader requests. Enums are declared weakest first, so "at least" is ">=".
  std::vector<Incompatibility> out;
  auto add = [&](std::string policy, std::string wv, std::string rv) {
    out.push_back({std::move(policy), std::move(wv), std::move(rv)});
  };
  if (w.reliability < r.reliability)
    add("reliability", to_string(w.reliability), to_string(r.reliability));
  if (w.durability < r.durability)
    add("durability", to_string(w.durability), to_string(r.durability));
  if (w.deadline > r.deadline)
    add("deadline", to_string(w.deadline), to_string(r.deadline));
  if (w.latency_budget > r.latency_budget)
    add("latency_budget", to_string(w.latency_budget), to_string(r.latency_budget));
  if (w.liveliness < r.liveliness)
    add("liveliness.kind", to_string(w.liveliness), to_string(r.liveliness));
  if (w.lease_duration > r.lease_duration)
    add("liveliness.lease_duration", to_string(w.lease_duration), to_string(r.lease_duration));
  if (w.ownership != r.ownership)
    add("ownership", to_string(w.ownership), to_string(r.ownership));
  if (w.destination_order < r.destination_order)
    add("destination_order", to_string(w.destination_order), to_string(r.destination_order));
  return out;
}

std::string describe(const Policies& p) {
  std::ostringstream os;
  os << "reliability: " << to_string(p.reliability)
     << " (max_blocking_time " << to_string(p.max_blocking_time) << ")\n"
     << "history: " << history_text(p.history) << "\n"
     << "durability: " << to_string(p.durability) << "\n"
     << "durability_service.history: " << history_text(p.durability_service.history) << "\n"
     << "deadline: " << to_string(p.deadline) << "\n"
     << "latency_budget: " << to_string(p.latency_budget) << "\n"
     << "lifespan: " << to_string(p.lifespan) << "\n"
     << "liveliness: " << to_string(p.liveliness) << " (lease " << to_string(p.lease_duration)
     << ")\n"
     << "ownership: " << to_string(p.ownership) << " (strength " << p.ownership_strength << ")\n"
     << "resource_limits: " << limit_text(p.resource_limits.max_samples) << " samples, "
     << limit_text(p.resource_limits.max_instances) << " instances, "
     << limit_text(p.resource_limits.max_samples_per_instance) << " per instance\n"
     << "transport_priority: " << p.transport_priority << "\n"
     << "destination_order: " << to_string(p.destination_order) << "\n"
     << "autodispose_unregistered_instances: "
     << (p.autodispose_unregistered_instances ? "true" : "false") << "\n";
  return os.str();
}

}  // namespace mitori::qos
