#include <cstdlib>
#include <system_error>

#include "mitori/qos/catalogue.hpp"

namespace mitori::qos {

std::filesystem::path installed_prefix() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const auto prefix = exe.parent_path().parent_path();
  return std::filesystem::is_directory(prefix / "share" / "mitori", ec) ? prefix : std::filesystem::path{};
}

std::filesystem::path installed_data_dir(const std::string& subdir, const std::string& probe_file) {
  const auto prefix = installed_prefix();
  if (prefix.empty()) return {};
  const auto installed = prefix / "share" / "mitori" / subdir;
  std::error_code ec;
  return std::filesystem::exists(installed / probe_file, ec) ? installed : std::filesystem::path{};
}

std::filesystem::path default_qos_dir() {
  if (const char* env = std::getenv("MITORI_QOS_DIR"); env != nullptr && *env != '\0') return env;
  if (auto installed = installed_data_dir("qos", "profiles.yaml"); !installed.empty()) return installed;
  return MITORI_SOURCE_QOS_DIR;
}

}  // namespace mitori::qos
