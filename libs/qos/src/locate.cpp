#include <cstdlib>
#include <system_error>

#include "mitori/qos/catalogue.hpp"

namespace mitori::qos {

std::filesystem::path default_qos_dir() {
  if (const char* env = std::getenv("MITORI_QOS_DIR"); env != nullptr && *env != '\0') return env;
  // An installed tree is <prefix>/bin/<exe> next to <prefix>/share/mitori/qos, wherever the
  // prefix was copied to.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "mitori" / "qos";
    if (std::filesystem::exists(installed / "profiles.yaml", ec)) return installed;
  }
  return MITORI_SOURCE_QOS_DIR;
}

}  // namespace mitori::qos
