// The one lifecycle owner of a service process: common flags, logging, the participant,
// health publication and clean shutdown on SIGINT/SIGTERM. A service main is a call to run().
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "mitori/runtime/config.hpp"
#include "mitori/runtime/service.hpp"

namespace mitori::runtime {

struct ServiceInfo {
  std::string default_name;  // the --name when none is given
  std::string description;   // the first line of --help
  // The service reads the part pair's models (config key `parts`): it takes --parts, which wins
  // over the config file, so `mitori launch` gives every service of a deployment the same pair.
  bool uses_parts = false;
};

// Builds the service from its parsed config file. Throws ConfigError on a bad config.
using ServiceFactory = std::function<std::unique_ptr<Service>(ConfigMap& config)>;

// Parses the flags, runs the service until SIGINT/SIGTERM or a fatal error, returns the
// process exit code: 0 after a clean stop, 1 on a failure while running, 2 on a usage or
// setup error (flags, config or QoS files, Cyclone configuration, start-up of the service).
int run(int argc, char** argv, const ServiceInfo& info, const ServiceFactory& make_service);

}  // namespace mitori::runtime
