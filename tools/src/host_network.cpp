#include "host_network.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <fstream>
#include <set>

namespace mitori::tools {

namespace {

struct LocalInterface {
  std::string name;
  unsigned flags = 0;
  std::vector<std::string> addresses;
};

std::vector<LocalInterface> local_interfaces() {
  std::vector<LocalInterface> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    LocalInterface* entry = nullptr;
    for (auto& i : out)
      if (i.name == a->ifa_name) entry = &i;
    if (entry == nullptr) {
      out.push_back({a->ifa_name, a->ifa_flags, {}});
      entry = &out.back();
    }
    if (a->ifa_addr == nullptr) continue;
    char text[INET6_ADDRSTRLEN] = {};
    if (a->ifa_addr->sa_family == AF_INET)
      inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(a->ifa_addr)->sin_addr, text, sizeof text);
    else if (a->ifa_addr->sa_family == AF_INET6)
      inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(a->ifa_addr)->sin6_addr, text, sizeof text);
    else
      continue;
    entry->addresses.emplace_back(text);
  }
  freeifaddrs(list);
  return out;
}

std::string describe(const std::vector<LocalInterface>& interfaces) {
  std::string text;
  for (const auto& i : interfaces) {
    text += (text.empty() ? "" : ", ") + i.name;
    if (!i.addresses.empty()) {
      text += " (";
      for (size_t k = 0; k < i.addresses.size(); ++k) text += (k ? " " : "") + i.addresses[k];
      text += ")";
    }
  }
  return text;
}

uint64_t read_sysctl(const char* path) {
  std::ifstream in(path);
  uint64_t v = 0;
  in >> v;
  return v;
}

}  // namespace

NetworkCheck check_host_network(const deploy::HostSpec& host, const deploy::DdsSettings& dds) {
  NetworkCheck check;
  const auto interfaces = local_interfaces();
  const LocalInterface* chosen = nullptr;
  if (!host.interface.empty()) {
    for (const auto& i : interfaces)
      if (i.name == host.interface) chosen = &i;
    if (chosen == nullptr)
      check.errors.push_back("host '" + host.name + "': interface '" + host.interface +
                             "' does not exist on this machine; it has: " + describe(interfaces));
  }
  if (!host.address.empty()) {
    const LocalInterface* owner = nullptr;
    for (const auto& i : interfaces)
      for (const auto& a : i.addresses)
        if (a == host.address) owner = &i;
    if (owner == nullptr)
      check.errors.push_back("host '" + host.name + "': address " + host.address +
                             " is not one of this machine's; it has: " + describe(interfaces));
    else if (chosen != nullptr && owner != chosen)
      check.errors.push_back("host '" + host.name + "': address " + host.address + " is on " + owner->name +
                             ", not on interface " + host.interface);
    if (chosen == nullptr) chosen = owner;
  }
  if (chosen != nullptr && host.multicast && (chosen->flags & IFF_MULTICAST) == 0)
    check.warnings.push_back("host '" + host.name + "': interface " + chosen->name +
                             " cannot do multicast; Cyclone will disable it (set multicast: false "
                             "to discover by unicast peers instead)");
  if (chosen != nullptr && (chosen->flags & IFF_UP) == 0)
    check.warnings.push_back("host '" + host.name + "': interface " + chosen->name + " is down");
  const auto wanted = deploy::memsize_bytes(dds.socket_receive_buffer).value_or(0);
  const uint64_t rmem_max = read_sysctl("/proc/sys/net/core/rmem_max");
  if (rmem_max > 0 && rmem_max < static_cast<uint64_t>(wanted))
    check.warnings.push_back("net.core.rmem_max is " + std::to_string(rmem_max) + " bytes, below the " +
                             dds.socket_receive_buffer +
                             " receive buffer asked for: large depth frames may be dropped "
                             "(sysctl -w net.core.rmem_max=" +
                             std::to_string(wanted) + ")");
  return check;
}

}  // namespace mitori::tools
