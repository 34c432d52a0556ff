// What `mitori launch` and `mitori deploy ...` share: loading a deployment file with every
// problem reported, choosing this machine's host, and where a host's logs go.
#pragma once

#include <filesystem>
#include <string>

#include "mitori/deploy/deployment.hpp"

namespace mitori::tools {

// Throws ToolError listing every problem of the file, one per line.
deploy::Deployment load_deployment(const std::string& file);
// `name`, or this machine's hostname when empty; ToolError naming the file's hosts if absent.
const deploy::HostSpec& select_host(const deploy::Deployment& deployment, const std::string& name);
// --log-dir if given (this host's folder), else <the file's log_dir>/<host>, else
// $XDG_STATE_HOME/mitori/<name>/<host>: hosts never share a folder.
std::filesystem::path host_log_dir(const deploy::Deployment& deployment, const deploy::HostSpec& host,
                                   const std::string& override_dir);
std::filesystem::path self_executable();
std::string this_hostname();

}  // namespace mitori::tools
