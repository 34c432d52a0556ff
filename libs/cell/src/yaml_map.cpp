#include "yaml_map.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "mitori/cell/cell_files.hpp"

namespace mitori::cell::detail {

namespace {

std::string joined(const std::vector<std::string>& keys) {
  std::string text;
  for (const auto& key : keys) text += (text.empty() ? "" : ", ") + key;
  return text;
}

// A value as the file wrote it, for messages: a scalar as is, a list as [a, b].
std::string text_of(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

bool parse_double(const std::string& text, double& v) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  return error == std::errc() && end == text.data() + text.size() && !text.empty();
}

}  // namespace

YAML::Node load_yaml(const std::filesystem::path& file, const std::string& what) {
  std::ifstream in(file);
  if (!in) throw FileError(file.string() + ": cannot open the " + what);
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw FileError(file.string() + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
}

YamlMap::YamlMap(std::string file, const YAML::Node& node, std::string prefix, std::vector<std::string> keys)
    : file_(std::move(file)), prefix_(std::move(prefix)), node_(node), keys_(std::move(keys)) {
  if (!node_.IsMap())
    fail_at(node_, (prefix_.empty() ? "the file" : "field '" + prefix_.substr(0, prefix_.size() - 1) + "'") +
                       " must be a map of " + joined(keys_));
  for (const auto& kv : node_) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (std::find(keys_.begin(), keys_.end(), key) == keys_.end())
      fail_at(kv.first, "field '" + prefix_ + key + "': unknown field (known: " + joined(keys_) + ")");
    if (values_.contains(key)) fail_at(kv.first, "field '" + prefix_ + key + "': given twice");
    values_.emplace(key, kv.second);
  }
}

const YAML::Node& YamlMap::value(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) {
    std::string where = file_;
    if (node_.Mark().line >= 0 && !prefix_.empty()) where += ":" + std::to_string(node_.Mark().line + 1);
    throw FileError(where + ": field '" + prefix_ + key + "' is missing");
  }
  return it->second;
}

std::string YamlMap::scalar(const std::string& key) const {
  const YAML::Node& n = value(key);
  if (!n.IsScalar()) fail(key, "expected a single value");
  return n.Scalar();
}

uint32_t YamlMap::size(const std::string& key) const {
  const std::string text = scalar(key);
  long long v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size() || text.empty())
    fail(key, "expected a whole number of pixels");
  if (v < 1 || v > 65535) fail(key, "must be between 1 and 65535");
  return static_cast<uint32_t>(v);
}

double YamlMap::number(const std::string& key) const {
  double v = 0;
  if (!parse_double(scalar(key), v)) fail(key, "expected a number");
  if (!std::isfinite(v)) fail(key, "must be finite");
  return v;
}

std::vector<double> YamlMap::numbers(const std::string& key, size_t n) const {
  const YAML::Node& list = value(key);
  const std::string expected = "expected a list of " + std::to_string(n) + " numbers";
  if (!list.IsSequence() || list.size() != n) fail(key, expected);
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i)
    if (!list[i].IsScalar() || !parse_double(list[i].Scalar(), out[i]) || !std::isfinite(out[i]))
      fail(key, expected + " (finite)");
  return out;
}

Eigen::Vector3d YamlMap::point(const std::string& key) const {
  const auto p = numbers(key, 3);
  return {p[0], p[1], p[2]};
}

YamlMap YamlMap::map(const std::string& key, std::vector<std::string> keys) const {
  return YamlMap(file_, value(key), prefix_ + key + ".", std::move(keys));
}

void YamlMap::fail(const std::string& key, const std::string& why) const {
  const YAML::Node& n = values_.at(key);
  fail_at(n, "field '" + prefix_ + key + "', value '" + text_of(n) + "': " + why);
}

void YamlMap::fail_at(const YAML::Node& n, const std::string& why) const {
  std::string where = file_;
  if (n.IsDefined() && n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1);
  throw FileError(where + ": " + why);
}

}  // namespace mitori::cell::detail
