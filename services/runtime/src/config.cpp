#include "mitori/runtime/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace mitori::runtime {

ConfigMap::ConfigMap(std::unique_ptr<YAML::Node> root, std::string source)
    : root_(std::move(root)), source_(std::move(source)) {}
ConfigMap::ConfigMap(ConfigMap&&) noexcept = default;
ConfigMap& ConfigMap::operator=(ConfigMap&&) noexcept = default;
ConfigMap::~ConfigMap() = default;

ConfigMap ConfigMap::load(const std::filesystem::path& file) {
  if (file.empty()) return parse("{}", "(defaults)");
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open config file");
  std::ostringstream os;
  os << in.rdbuf();
  return parse(os.str(), file.string());
}

ConfigMap ConfigMap::parse(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source_name + ": a config file is a map of fields");
  return ConfigMap(std::make_unique<YAML::Node>(root), source_name);
}

void ConfigMap::set(const std::string& key, const std::string& value, const std::string& origin) {
  (*root_)[key] = value;
  overridden_[key] = origin;
}

const std::string& ConfigMap::origin(const std::string& key) const {
  const auto it = overridden_.find(key);
  return it == overridden_.end() ? source_ : it->second;
}

std::optional<std::string> ConfigMap::find(const std::string& key) {
  used_.insert(key);
  for (const auto& kv : *root_) {
    if (kv.first.Scalar() == key) {
      if (!kv.second.IsScalar()) fail(key, "expected a single value");
      return kv.second.Scalar();
    }
  }
  return std::nullopt;
}

void ConfigMap::fail(const std::string& key, const std::string& why) const {
  if (const auto it = overridden_.find(key); it != overridden_.end())
    throw ConfigError(it->second + " " + (*root_)[key].Scalar() + ": " + why);
  std::string where = source_;
  std::string value;
  for (const auto& kv : *root_) {
    if (kv.first.Scalar() == key) {
      where += ":" + std::to_string(kv.first.Mark().line + 1);
      if (kv.second.IsScalar()) value = kv.second.Scalar();
    }
  }
  throw ConfigError(where + ": field '" + key + "', value '" + value + "': " + why);
}

namespace {

// Parses the whole of `text` with `parse` (std::stod or std::stoll style); false if it is not
// a complete number.
template <class T, class Parse>
bool parse_all(const std::string& text, Parse parse, T& out) {
  try {
    size_t used = 0;
    out = parse(text, &used);
    return used == text.size();
  } catch (const std::logic_error&) {
    return false;
  }
}

}  // namespace

std::array<double, 3> ConfigMap::triple(const std::string& prefix, const std::array<double, 3>& fallback, double min,
                                        double max) {
  return {number(prefix + "_x", fallback[0], min, max), number(prefix + "_y", fallback[1], min, max),
          number(prefix + "_z", fallback[2], min, max)};
}

double ConfigMap::number(const std::string& key, double fallback, double min, double max) {
  const auto n = find(key);
  if (!n) return fallback;
  double v = 0;
  if (!parse_all(
          *n, [](const std::string& t, size_t* used) { return std::stod(t, used); }, v))
    fail(key, "expected a number");
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream os;
    os << "must be between " << min << " and " << max;
    fail(key, os.str());
  }
  return v;
}

int64_t ConfigMap::integer(const std::string& key, int64_t fallback, int64_t min, int64_t max) {
  const auto n = find(key);
  if (!n) return fallback;
  int64_t v = 0;
  if (!parse_all(
          *n, [](const std::string& t, size_t* used) { return std::stoll(t, used); }, v))
    fail(key, "expected an integer");
  if (v < min || v > max) fail(key, "must be between " + std::to_string(min) + " and " + std::to_string(max));
  return v;
}

std::string ConfigMap::text(const std::string& key, const std::string& fallback, size_t max_length) {
  const auto n = find(key);
  if (!n) return fallback;
  const std::string v = (*n);
  if (v.empty() || v.size() > max_length) fail(key, "must be 1 to " + std::to_string(max_length) + " characters");
  return v;
}

bool ConfigMap::flag(const std::string& key, bool fallback) {
  const auto n = find(key);
  if (!n) return fallback;
  if ((*n) == "true") return true;
  if ((*n) == "false") return false;
  fail(key, "expected true or false");
}

void ConfigMap::finish() const {
  for (const auto& kv : *root_) {
    const std::string key = kv.first.Scalar();
    if (!used_.contains(key)) {
      std::string known;
      for (const auto& k : used_) known += known.empty() ? k : ", " + k;
      throw ConfigError(source_ + ":" + std::to_string(kv.first.Mark().line + 1) + ": field '" + key +
                        "': unknown field (known: " + known + ")");
    }
  }
}

}  // namespace mitori::runtime
