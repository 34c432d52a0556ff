#include "deploy_common.hpp"

#include <unistd.h>

#include <cstdlib>

#include "live.hpp"

namespace mitori::tools {

deploy::Deployment load_deployment(const std::string& file) {
  try {
    return deploy::load(file);
  } catch (const deploy::DeploymentError& e) {
    std::string text = file + ": " + std::to_string(e.problems().size()) + " problem(s):";
    for (const auto& p : e.problems()) text += "\n  " + p.to_string();
    throw ToolError(text);
  }
}

std::string this_hostname() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

const deploy::HostSpec& select_host(const deploy::Deployment& deployment, const std::string& name) {
  const std::string wanted = name.empty() ? this_hostname() : name;
  if (const auto* host = deployment.find_host(wanted)) return *host;
  std::string known;
  for (const auto& h : deployment.host_names()) known += (known.empty() ? "" : ", ") + h;
  throw ToolError(deployment.file.string() + ": no host '" + wanted + "'" +
                  (name.empty() ? " (this machine's hostname; choose one with --host)" : "") +
                  "; the file has: " + known);
}

std::filesystem::path host_log_dir(const deploy::Deployment& deployment, const deploy::HostSpec& host,
                                   const std::string& override_dir) {
  if (!override_dir.empty()) return std::filesystem::absolute(override_dir);
  if (!deployment.log_dir.empty()) return deployment.log_dir / host.name;
  std::filesystem::path state;
  if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg != nullptr && *xdg != '\0')
    state = xdg;
  else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    state = std::filesystem::path(home) / ".local" / "state";
  else
    state = std::filesystem::temp_directory_path();
  return state / "mitori" / deployment.name / host.name;
}

std::filesystem::path self_executable() { return std::filesystem::read_symlink("/proc/self/exe"); }

}  // namespace mitori::tools
