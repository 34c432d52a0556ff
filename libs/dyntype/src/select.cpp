#include "mitori/dyntype/select.hpp"

#include <charconv>
#include <string>

namespace mitori::dyn {
namespace {

bool parse_index(std::string_view s, std::size_t& out) {
  if (s.empty()) return false;
  const auto* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end;
}

const nlohmann::ordered_json* step(const nlohmann::ordered_json* v, std::string_view key) {
  if (v->is_object()) {
    if (auto it = v->find(std::string(key)); it != v->end()) return &*it;
    // A decoded summary keeps the first elements in "head".
    std::size_t i = 0;
    if (parse_index(key, i) && v->contains("length") && v->contains("head")) {
      const auto& head = (*v)["head"];
      return head.is_array() && i < head.size() ? &head[i] : nullptr;
    }
    return nullptr;
  }
  std::size_t i = 0;
  if (v->is_array() && parse_index(key, i) && i < v->size()) return &(*v)[i];
  return nullptr;
}

}  // namespace

const nlohmann::ordered_json* find_field(const nlohmann::ordered_json& value, std::string_view path) {
  const nlohmann::ordered_json* v = &value;
  std::size_t i = 0;
  if (path.empty()) return v;
  while (i <= path.size()) {
    // One segment: up to the next '.' or '['.
    std::size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j > i) {
      v = step(v, path.substr(i, j - i));
      if (!v) return nullptr;
    } else if (j == i && (j >= path.size() || path[j] == '.')) {
      return nullptr;  // an empty segment: "a..b", a trailing '.'
    }
    while (j < path.size() && path[j] == '[') {
      const auto close = path.find(']', j);
      if (close == std::string_view::npos) return nullptr;
      v = step(v, path.substr(j + 1, close - j - 1));
      if (!v) return nullptr;
      j = close + 1;
    }
    if (j >= path.size()) return v;
    if (path[j] != '.') return nullptr;
    i = j + 1;
    if (i >= path.size()) return nullptr;
  }
  return v;
}

nlohmann::ordered_json select_field(const nlohmann::ordered_json& value, std::string_view path) {
  const nlohmann::ordered_json* v = find_field(value, path);
  return v ? *v : nlohmann::ordered_json();
}

}  // namespace mitori::dyn
