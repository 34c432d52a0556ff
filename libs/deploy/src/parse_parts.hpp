// The parts of parse(): the document and its hosts (parse.cpp) hand the dds: section to
// parse_dds.cpp and each service to parse_service.cpp.
#pragma once

#include <filesystem>

#include "mitori/deploy/deployment.hpp"
#include "yaml_fields.hpp"

namespace mitori::deploy::detail {

DdsSettings parse_dds(Problems& problems, const Value& dds);

// Every field but the name's uniqueness, which needs the whole deployment.
ServiceSpec parse_service(Problems& problems, const Value& service, const std::filesystem::path& folder);

}  // namespace mitori::deploy::detail
