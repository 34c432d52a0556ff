#include "mitori/deploy/deployment.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "host_lookup.hpp"
#include "values.hpp"

namespace mitori::deploy {

const HostSpec* Deployment::find_host(const std::string& host) const {
  for (const auto& h : hosts)
    if (h.name == host) return &h;
  return nullptr;
}

std::vector<std::string> Deployment::host_names() const {
  std::vector<std::string> names;
  names.reserve(hosts.size());
  for (const auto& h : hosts) names.push_back(h.name);
  return names;
}

std::optional<int64_t> memsize_bytes(const std::string& text) { return detail::memsize_bytes(text); }

namespace detail {

const HostSpec& host_or_throw(const Deployment& deployment, const std::string& host) {
  if (const auto* found = deployment.find_host(host)) return *found;
  std::string known;
  for (const auto& name : deployment.host_names()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("deployment '" + deployment.name + "' (" + deployment.file.string() + ") has no host '" +
                              host + "'; its hosts: " + (known.empty() ? "none" : known));
}

}  // namespace detail
}  // namespace mitori::deploy
