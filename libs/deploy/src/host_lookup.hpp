// The one lookup the generators share, so an unknown host reads the same from every command.
#pragma once

#include <string>

#include "mitori/deploy/deployment.hpp"

namespace mitori::deploy::detail {

// Throws std::invalid_argument naming the host and the deployment's hosts.
const HostSpec& host_or_throw(const Deployment& deployment, const std::string& host);

}  // namespace mitori::deploy::detail
