#include "mitori/qos/policies.hpp"

#include <sstream>

namespace mitori::qos {

namespace {

template <class E, size_t N>
std::string name_of(const EnumName<E> (&names)[N], E v) {
  for (const auto& [name, value] : names)
    if (value == v) return std::string(name);
  return "?";
}

}  // namespace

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

std::string to_string(Reliability v) { return name_of(kReliabilityNames, v); }
std::string to_string(HistoryKind v) { return name_of(kHistoryKindNames, v); }
std::string to_string(Durability v) { return name_of(kDurabilityNames, v); }
std::string to_string(Liveliness v) { return name_of(kLivelinessNames, v); }
std::string to_string(Ownership v) { return name_of(kOwnershipNames, v); }
std::string to_string(DestinationOrder v) { return name_of(kDestinationOrderNames, v); }

}  // namespace mitori::qos
