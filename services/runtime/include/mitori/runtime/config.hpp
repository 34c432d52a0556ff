// Typed reading of a service's YAML config file. Each service parses its file once into a
// struct with units in the field names; every error names the file, line, field and value,
// and a key the service does not know is an error (a typo must not silently use a default).
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

namespace YAML {
class Node;
}

namespace mitori::runtime {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigMap {
 public:
  // An empty path gives an empty map: every field takes its default.
  static ConfigMap load(const std::filesystem::path& file);
  static ConfigMap parse(const std::string& yaml_text, const std::string& source_name);

  ConfigMap(ConfigMap&&) noexcept;
  ConfigMap& operator=(ConfigMap&&) noexcept;
  ~ConfigMap();

  double number(const std::string& key, double fallback, double min, double max);
  // A point or vector as three keys <prefix>_x, <prefix>_y, <prefix>_z, each with its fallback.
  std::array<double, 3> triple(const std::string& prefix, const std::array<double, 3>& fallback, double min,
                               double max);
  int64_t integer(const std::string& key, int64_t fallback, int64_t min, int64_t max);
  std::string text(const std::string& key, const std::string& fallback, size_t max_length);
  bool flag(const std::string& key, bool fallback);

  // Sets `key` to `value` over the file's, as the command line's `origin` (errors then name it).
  void set(const std::string& key, const std::string& value, const std::string& origin);

  // Throws if the file holds a key no getter asked for.
  void finish() const;

  const std::string& source() const { return source_; }
  // Where `key`'s value came from: the flag that set it, else the file.
  const std::string& origin(const std::string& key) const;

 private:
  ConfigMap(std::unique_ptr<YAML::Node> root, std::string source);
  std::optional<std::string> find(const std::string& key);
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

  std::unique_ptr<YAML::Node> root_;
  std::string source_;
  std::set<std::string> used_;
  std::map<std::string, std::string> overridden_;  // key -> the flag that set it
};

}  // namespace mitori::runtime
