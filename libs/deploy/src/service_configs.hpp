// The services of a deployment with their configs' top level, for the checks that look into
// what a service's config makes of it (the topics it reads, the shared files it names).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "mitori/deploy/deployment.hpp"

namespace mitori::deploy::detail {

struct ServiceNode {
  const HostSpec* host;
  const ServiceSpec* service;
  YAML::Node config;  // its top level, or null (no config, or one that does not read: deploy
                      // check reports config files on its own)

  // The top-level scalar `key` of its config, or `fallback`; empty for an empty key.
  std::string value(const std::string& key, const std::string& fallback) const;
  // "perception (host vision-pc, perception)"
  std::string label() const;
};

std::vector<ServiceNode> service_nodes(const Deployment& d);

}  // namespace mitori::deploy::detail
