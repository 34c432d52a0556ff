// Does this machine match its host entry? Checked before any service starts, because Cyclone
// given a missing interface fails each service with a less helpful message, and a wrong
// address silently makes this host unreachable for unicast peers.
#pragma once

#include <string>
#include <vector>

#include "mitori/deploy/deployment.hpp"

namespace mitori::tools {

struct NetworkCheck {
  std::vector<std::string> errors;    // the services cannot work: do not start them
  std::vector<std::string> warnings;  // they will work, worse than the file intends
};

NetworkCheck check_host_network(const deploy::HostSpec& host, const deploy::DdsSettings& dds);

}  // namespace mitori::tools
