#include <cstdlib>
#include <system_error>

#include "mitori/qos/catalogue.hpp"

namespace mitori::qos {

std::filesystem::path installed_data_dir(const std::string& subdir, const std::string& probe_file) {
  // An installed tree is <prefix>/bin/<exe> next to <prefix>/share/mitori/<subdir>, wherever
  // the prefix was copied to.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const auto installed = exe.parent_path().parent_path() / "share" / "mitori" / subdir;
  return std::filesystem::exists(installed / probe_file, ec) ? installed : std::filesystem::path{};
}

std::filesystem::path default_qos_dir() {
  if (const char* env = std::getenv("MITORI_QOS_DIR"); env != nullptr && *env != '\0') return env;
  if (auto installed = installed_data_dir("qos", "profiles.yaml"); !installed.empty()) return installed;
  return MITORI_SOURCE_QOS_DIR;
}

}  // namespace mitori::qos
