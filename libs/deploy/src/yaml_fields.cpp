#include "yaml_fields.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <system_error>

namespace mitori::deploy::detail {

void Problems::add(int line, const std::string& path, const std::string& message) {
  problems_.push_back({file_, line, path, message});
}

std::vector<Problem> Problems::take() {
  std::stable_sort(problems_.begin(), problems_.end(),
                   [](const Problem& a, const Problem& b) { return a.line < b.line; });
  return std::move(problems_);
}

int Value::line() const {
  const int zero_based = node.Mark().line;
  return zero_based >= 0 ? zero_based + 1 : 0;
}

std::string Value::text() const {
  if (!node.IsDefined() || node.IsNull()) return "";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter flow;
  flow << YAML::Flow << node;
  return flow.c_str();
}

Value Value::item(std::size_t index, const YAML::Node& item_node) const {
  return {item_node, path + "[" + std::to_string(index) + "]"};
}

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string join(const std::vector<std::string>& words) {
  std::string text;
  for (const auto& word : words) text += (text.empty() ? "" : ", ") + word;
  return text;
}

void bad_value(Problems& problems, const Value& value, const std::string& why) {
  problems.add(value.line(), value.path, "value '" + value.text() + "': " + why);
}

namespace {

const char* kind_of(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  if (node.IsNull()) return "nothing";
  return "a single value";
}

// std::from_chars over the whole text: no leading '+', no trailing junk.
template <class Number>
std::optional<Number> whole_number(const std::string& text) {
  Number number{};
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;  // YAML writes +5 for 5
  const auto [end, error] = std::from_chars(first, last, number);
  if (error != std::errc() || end != last || first == last) return std::nullopt;
  return number;
}

}  // namespace

std::optional<std::string> read_scalar(Problems& problems, const Value& value) {
  if (value.node.IsScalar()) return value.node.Scalar();
  bad_value(problems, value, std::string("expected a single value, not ") + kind_of(value.node));
  return std::nullopt;
}

std::optional<int> read_int(Problems& problems, const Value& value, int min, int max) {
  const auto text = read_scalar(problems, value);
  if (!text) return std::nullopt;
  const auto number = whole_number<long long>(*text);
  if (!number) {
    bad_value(problems, value, "expected a whole number");
    return std::nullopt;
  }
  if (*number < min || *number > max) {
    bad_value(problems, value,
              max == INT_MAX ? "must be " + std::to_string(min) + " or more"
                             : "must be between " + std::to_string(min) + " and " + std::to_string(max));
    return std::nullopt;
  }
  return static_cast<int>(*number);
}

std::optional<double> read_positive(Problems& problems, const Value& value) {
  const auto text = read_scalar(problems, value);
  if (!text) return std::nullopt;
  // from_chars also takes "inf" and "nan"; neither is a duration.
  const auto number = whole_number<double>(*text);
  if (!number || !std::isfinite(*number)) {
    bad_value(problems, value, "expected a number");
    return std::nullopt;
  }
  if (*number <= 0) {
    bad_value(problems, value, "must be more than 0");
    return std::nullopt;
  }
  return *number;
}

std::optional<bool> read_bool(Problems& problems, const Value& value) {
  const auto text = read_scalar(problems, value);
  if (!text) return std::nullopt;
  // The YAML 1.2 spellings only: "no" or "off" as a boolean surprises more people than it helps.
  for (const char* yes : {"true", "True", "TRUE"})
    if (*text == yes) return true;
  for (const char* no : {"false", "False", "FALSE"})
    if (*text == no) return false;
  bad_value(problems, value, "expected true or false");
  return std::nullopt;
}

std::optional<std::string> read_choice(Problems& problems, const Value& value,
                                       const std::vector<std::string>& choices) {
  const auto text = read_scalar(problems, value);
  if (!text) return std::nullopt;
  if (std::find(choices.begin(), choices.end(), *text) != choices.end()) return text;
  bad_value(problems, value, "must be one of " + join(choices));
  return std::nullopt;
}

std::vector<Value> read_list(Problems& problems, const Value& value) {
  std::vector<Value> items;
  if (value.node.IsNull()) return items;
  if (!value.node.IsSequence()) {
    bad_value(problems, value, std::string("expected a list, not ") + kind_of(value.node));
    return items;
  }
  for (std::size_t i = 0; i < value.node.size(); ++i) items.push_back(value.item(i, value.node[i]));
  return items;
}

Fields::Fields(Problems& problems, const Value& map, std::vector<std::string> allowed_keys)
    : Fields(problems, map, std::optional(std::move(allowed_keys))) {}

Fields::Fields(Problems& problems, const Value& map) : Fields(problems, map, std::nullopt) {}

Fields::Fields(Problems& problems, const Value& map, std::optional<std::vector<std::string>> allowed)
    : problems_(problems), map_(map) {
  if (map.node.IsNull()) {
    is_map_ = true;
    return;
  }
  if (!map.node.IsMap()) {
    bad_value(problems, map, std::string("expected a map, not ") + kind_of(map.node));
    return;
  }
  is_map_ = true;
  for (const auto& pair : map.node) {
    const Value key{pair.first, map.path};
    if (!pair.first.IsScalar()) {
      bad_value(problems, key, "a key must be a single value");
      continue;
    }
    const std::string& name = pair.first.Scalar();
    const Value value{pair.second, child_path(map.path, name)};
    const Value named_key{pair.first, value.path};
    if (allowed && std::find(allowed->begin(), allowed->end(), name) == allowed->end()) {
      problems.add(named_key.line(), named_key.path,
                   "unknown key '" + name + "' (allowed here: " + join(*allowed) + ")");
      continue;
    }
    // yaml-cpp keeps both of a repeated key; which one wins would be a guess.
    if (const auto earlier = index_of_.find(name); earlier != index_of_.end()) {
      problems.add(named_key.line(), named_key.path,
                   "key '" + name + "' given twice (first on line " +
                       std::to_string(pairs_[earlier->second].first.line()) + ")");
      continue;
    }
    index_of_.emplace(name, pairs_.size());
    pairs_.emplace_back(named_key, value);
  }
}

std::optional<Value> Fields::get(const std::string& key) const {
  const auto found = index_of_.find(key);
  if (found == index_of_.end()) return std::nullopt;
  return pairs_[found->second].second;
}

std::optional<Value> Fields::require(const std::string& key) const {
  auto value = get(key);
  // A value that is not a map at all was reported as that; its keys are not missing too.
  if (!value && is_map_) {
    // A key missing from a nested map is placed at that map; from the document, nowhere.
    const int line = map_.path.empty() ? 0 : map_.line();
    problems_.add(line, child_path(map_.path, key), "required key '" + key + "' is missing");
  }
  return value;
}

void Fields::report_at_first_of(const std::vector<std::string>& keys, const std::string& message) const {
  for (const auto& key : keys) {
    if (const auto value = get(key)) {
      problems_.add(value->line(), value->path, message);
      return;
    }
  }
  problems_.add(map_.line(), map_.path, message);
}

std::optional<std::string> Fields::scalar(const std::string& key) const {
  const auto value = get(key);
  return value ? read_scalar(problems_, *value) : std::nullopt;
}

std::optional<int> Fields::integer(const std::string& key, int min, int max) const {
  const auto value = get(key);
  return value ? read_int(problems_, *value, min, max) : std::nullopt;
}

std::optional<double> Fields::positive(const std::string& key) const {
  const auto value = get(key);
  return value ? read_positive(problems_, *value) : std::nullopt;
}

std::optional<bool> Fields::boolean(const std::string& key) const {
  const auto value = get(key);
  return value ? read_bool(problems_, *value) : std::nullopt;
}

std::optional<std::string> Fields::choice(const std::string& key, const std::vector<std::string>& choices) const {
  const auto value = get(key);
  return value ? read_choice(problems_, *value, choices) : std::nullopt;
}

}  // namespace mitori::deploy::detail
