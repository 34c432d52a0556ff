#include "mitori/runtime/data_files.hpp"

#include "mitori/qos/catalogue.hpp"

namespace mitori::runtime {

std::filesystem::path models_dir() {
  if (auto installed = qos::installed_data_dir("models", "peg.off"); !installed.empty()) return installed;
  return MITORI_SOURCE_MODELS_DIR;
}

std::filesystem::path model_file(const std::string& dir, const std::string& name) {
  return (dir.empty() ? models_dir() : std::filesystem::path(dir)) / (name + ".off");
}

}  // namespace mitori::runtime
