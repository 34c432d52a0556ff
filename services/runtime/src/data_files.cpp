#include "mitori/runtime/data_files.hpp"

#include <algorithm>
#include <stdexcept>

#include "mitori/qos/catalogue.hpp"

namespace mitori::runtime {

namespace fs = std::filesystem;

fs::path models_dir() {
  if (auto installed = qos::installed_data_dir("models", std::string(kDefaultParts) + "/peg.off"); !installed.empty())
    return installed;
  return MITORI_SOURCE_MODELS_DIR;
}

std::vector<std::string> catalogue_parts() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(models_dir(), ec))
    if (entry.is_directory() && fs::exists(entry.path() / "peg.off")) out.push_back(entry.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

fs::path parts_dir(const std::string& parts) {
  if (parts.empty()) throw std::invalid_argument("parts: empty; name a pair of the catalogue or a folder");
  const bool folder = parts.find('/') != std::string::npos;
  const fs::path dir = folder ? fs::path(parts) : models_dir() / parts;
  auto known = [] {
    std::string list;
    for (const auto& p : catalogue_parts()) list += (list.empty() ? "" : ", ") + p;
    return list;
  };
  if (!fs::is_directory(dir))
    throw std::invalid_argument("parts: '" + parts +
                                "': " + (folder ? "no such folder" : "no such pair in " + models_dir().string()) +
                                " (the catalogue: " + known() + ")");
  for (const char* model : {"peg.off", "block.off"})
    if (!fs::exists(dir / model))
      throw std::invalid_argument("parts: '" + parts + "': " + (dir / model).string() +
                                  " is missing (a pair's folder holds peg.off and block.off)");
  return dir;
}

fs::path read_parts(ConfigMap& config) {
  const std::string parts = config.text("parts", kDefaultParts, 4096);
  try {
    return parts_dir(parts);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config.origin("parts") + ": " + e.what());
  }
}

}  // namespace mitori::runtime
