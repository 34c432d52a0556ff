// The files a lab shares among its services: one camera calibration, one cell geometry. Each
// service's config names its file (or takes the shipped one); a deployment whose services read
// different ones, or a file that does not load, is caught before anything starts.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mitori/cell/calibration.hpp"
#include "mitori/cell/geometry.hpp"
#include "mitori/deploy/deployment.hpp"
#include "service_configs.hpp"
#include "yaml_fields.hpp"

namespace mitori::deploy {

namespace {

struct SharedFile {
  const char* what;  // "camera calibration"
  const char* key;   // the config key that names it
  const char* shipped_name;
  bool SharedFiles::*read_by;
  std::function<void(const std::filesystem::path&)> load;  // throws cell::FileError
};

void check(const std::vector<detail::ServiceNode>& nodes, const SharedFile& f, std::vector<std::string>& problems) {
  std::map<std::filesystem::path, std::vector<std::string>> readers;  // file -> its services
  for (const auto& n : nodes) {
    const Program* program = find_program(n.service->program);
    if (program == nullptr || !(program->files.*f.read_by)) continue;
    const auto file = cell::configured_file(n.value(f.key, ""), n.service->config, f.shipped_name);
    readers[file].push_back(n.service->name + " (" + n.host->name + ")");
  }
  for (const auto& [file, services] : readers) try {
      f.load(file);
    } catch (const cell::FileError& e) {
      problems.push_back("the " + std::string(f.what) + " of " + detail::join(services) +
                         " does not load: " + e.what());
    }
  if (readers.size() < 2) return;
  std::string which;
  for (const auto& [file, services] : readers) which += "\n    " + file.string() + ": " + detail::join(services);
  problems.push_back("the services read different " + std::string(f.what) + " files; a lab has one, which every " +
                     "service that reads it shares (name the same file under `" + f.key +
                     ":` in their configs):" + which);
}

}  // namespace

std::vector<std::string> shared_file_problems(const Deployment& d) {
  const auto nodes = detail::service_nodes(d);
  std::vector<std::string> problems;
  check(nodes,
        {"camera calibration", "calibration", cell::kCalibrationFile, &SharedFiles::calibration,
         [](const std::filesystem::path& file) { static_cast<void>(cell::load_calibration(file)); }},
        problems);
  check(nodes,
        {"cell geometry", "cell", cell::kCellFile, &SharedFiles::cell,
         [](const std::filesystem::path& file) { static_cast<void>(cell::load_cell_geometry(file)); }},
        problems);
  return problems;
}

}  // namespace mitori::deploy
