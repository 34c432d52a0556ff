#include "service_configs.hpp"

namespace mitori::deploy::detail {

std::string ServiceNode::value(const std::string& key, const std::string& fallback) const {
  if (key.empty()) return "";
  if (config.IsMap() && config[key] && config[key].IsScalar()) return config[key].Scalar();
  return fallback;
}

std::string ServiceNode::label() const {
  return service->name + " (host " + host->name + ", " + service->program + ")";
}

std::vector<ServiceNode> service_nodes(const Deployment& d) {
  std::vector<ServiceNode> nodes;
  for (const auto& h : d.hosts)
    for (const auto& s : h.services) {
      ServiceNode n{&h, &s, YAML::Node()};
      if (!s.config.empty()) try {
          n.config = YAML::LoadFile(s.config.string());
        } catch (const YAML::Exception&) {}
      nodes.push_back(std::move(n));
    }
  return nodes;
}

}  // namespace mitori::deploy::detail
