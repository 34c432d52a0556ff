// A strict reader of the cell's small YAML files: exactly the keys it knows, each once, each
// value checked, every error with the file, line, field and value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mitori::cell::detail {

// The top level of a YAML file; throws FileError if it cannot be read or is not YAML.
YAML::Node load_yaml(const std::filesystem::path& file, const std::string& what);

class YamlMap {
 public:
  // `node` must be a map of `keys` (each at most once); `prefix` names it in messages
  // ("world_T_camera." for a nested map, empty at the top).
  YamlMap(std::string file, const YAML::Node& node, std::string prefix, std::vector<std::string> keys);

  bool has(const std::string& key) const { return values_.contains(key); }
  uint32_t size(const std::string& key) const;  // a whole number of pixels, 1 to 65535
  double number(const std::string& key) const;  // finite
  // A list of n finite numbers ([x, y, z]).
  std::vector<double> numbers(const std::string& key, size_t n) const;
  Eigen::Vector3d point(const std::string& key) const;
  YamlMap map(const std::string& key, std::vector<std::string> keys) const;

  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

 private:
  const YAML::Node& value(const std::string& key) const;
  std::string scalar(const std::string& key) const;
  [[noreturn]] void fail_at(const YAML::Node& node, const std::string& why) const;

  std::string file_;
  std::string prefix_;
  YAML::Node node_;
  std::vector<std::string> keys_;
  std::map<std::string, YAML::Node> values_;
};

}  // namespace mitori::cell::detail
