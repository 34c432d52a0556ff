#include "mitori/cell/cell_files.hpp"

#include "mitori/qos/catalogue.hpp"

namespace mitori::cell {

std::filesystem::path shipped_config(const std::string& name) {
  if (auto installed = qos::installed_data_dir("deploy/config", name); !installed.empty()) return installed / name;
  return std::filesystem::path(MITORI_SOURCE_CONFIG_DIR) / name;
}

std::filesystem::path configured_file(const std::string& value, const std::filesystem::path& config_file,
                                      const std::string& shipped_name) {
  if (value.empty()) return shipped_config(shipped_name).lexically_normal();
  const std::filesystem::path path(value);
  if (path.is_absolute()) return path.lexically_normal();
  return (std::filesystem::absolute(config_file).parent_path() / path).lexically_normal();
}

}  // namespace mitori::cell
