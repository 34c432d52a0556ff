// Reading a deployment document while collecting every problem. Each reader checks one value,
// records what is wrong with it (file:line, the path in the document, the value and why) and
// returns nothing, so parsing carries on and the user sees every problem of a file at once.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mitori/deploy/deployment.hpp"

namespace mitori::deploy::detail {

class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}
  void add(int line, const std::string& path, const std::string& message);
  bool empty() const { return problems_.empty(); }
  // In file order (problems without a line first), whatever order the checks ran in.
  std::vector<Problem> take();

 private:
  std::string file_;
  std::vector<Problem> problems_;
};

// A value of the document and where it is: "hosts[1].services[0].program".
struct Value {
  YAML::Node node;
  std::string path;

  int line() const;          // 1-based; 0 when yaml-cpp has no mark for it
  std::string text() const;  // as written, for messages (lists and maps in flow style)
  Value item(std::size_t index, const YAML::Node& item_node) const;
};

std::string child_path(const std::string& parent, const std::string& key);
std::string join(const std::vector<std::string>& words);

// "value 'x': why", at the value's line.
void bad_value(Problems& problems, const Value& value, const std::string& why);

std::optional<std::string> read_scalar(Problems& problems, const Value& value);
std::optional<int> read_int(Problems& problems, const Value& value, int min, int max);
std::optional<double> read_positive(Problems& problems, const Value& value);
std::optional<bool> read_bool(Problems& problems, const Value& value);
std::optional<std::string> read_choice(Problems& problems, const Value& value, const std::vector<std::string>& choices);
// The items of a list; none for null (`args:` with nothing after it), a problem for anything else.
std::vector<Value> read_list(Problems& problems, const Value& value);

// A map of the document. Its keys are checked once (unknown, repeated, not text) against the
// allowed ones; then values are handed out by key. Null counts as an empty map.
class Fields {
 public:
  Fields(Problems& problems, const Value& map, std::vector<std::string> allowed_keys);
  // Any key is allowed (env: the keys are the user's names).
  Fields(Problems& problems, const Value& map);

  bool is_map() const { return is_map_; }
  // The pairs in document order (for maps with free keys, such as env).
  const std::vector<std::pair<Value, Value>>& pairs() const { return pairs_; }
  std::optional<Value> get(const std::string& key) const;
  std::optional<Value> require(const std::string& key) const;  // a problem when absent

  // A problem between several fields (max_delay_s < initial_delay_s): placed at the first of
  // keys the map gives, since a default cannot be where the mistake is; else at the map.
  void report_at_first_of(const std::vector<std::string>& keys, const std::string& message) const;

  // get(key) then the reader of that name: nullopt when absent or not valid.
  std::optional<std::string> scalar(const std::string& key) const;
  std::optional<int> integer(const std::string& key, int min, int max) const;
  std::optional<double> positive(const std::string& key) const;
  std::optional<bool> boolean(const std::string& key) const;
  std::optional<std::string> choice(const std::string& key, const std::vector<std::string>& choices) const;

 private:
  Fields(Problems& problems, const Value& map, std::optional<std::vector<std::string>> allowed);

  Problems& problems_;
  Value map_;
  bool is_map_ = false;
  std::vector<std::pair<Value, Value>> pairs_;
  std::map<std::string, std::size_t> index_of_;  // into pairs_
};

// Keeps the default when the value was absent or bad.
template <class T>
void set_if(T& target, std::optional<T> value) {
  if (value) target = std::move(*value);
}

}  // namespace mitori::deploy::detail
