#include "mitori/dyntype/select.hpp"

#include <charconv>
#include <optional>
#include <string>
#include <vector>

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

// The path's steps: "a.b[3].c" and "a.b.3.c" are both {a, b, 3, c}; nullopt when malformed
// (an empty segment, a trailing '.', an unclosed '[').
std::optional<std::vector<std::string_view>> split_path(std::string_view path) {
  std::vector<std::string_view> steps;
  if (path.empty()) return steps;
  std::size_t i = 0;
  while (true) {
    // One segment: up to the next '.' or '['.
    std::size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j > i)
      steps.push_back(path.substr(i, j - i));
    else if (j >= path.size() || path[j] == '.')
      return std::nullopt;  // an empty segment: "a..b", a trailing '.'
    while (j < path.size() && path[j] == '[') {
      const auto close = path.find(']', j);
      if (close == std::string_view::npos) return std::nullopt;
      steps.push_back(path.substr(j + 1, close - j - 1));
      j = close + 1;
    }
    if (j >= path.size()) return steps;
    if (path[j] != '.') return std::nullopt;
    i = j + 1;
    if (i >= path.size()) return std::nullopt;
  }
}

const nlohmann::ordered_json* find_field(const nlohmann::ordered_json& value, std::string_view path) {
  const auto steps = split_path(path);
  if (!steps) return nullptr;
  const nlohmann::ordered_json* v = &value;
  for (const auto s : *steps)
    if (!(v = step(v, s))) return nullptr;
  return v;
}

std::string field_problem(const Type& type, std::string_view path) {
  const auto steps = split_path(path);
  if (!steps || steps->empty()) return "'" + std::string(path) + "' is not a field path (a.b, a.3.b, a[3].b)";
  const Type* t = &type;
  std::size_t dims_used = 0;  // of the array t, indices already taken
  std::string at = type.name;
  for (const auto s : *steps) {
    if (t->kind == Kind::Struct) {
      const Member* m = find_member(*t, s);
      if (m == nullptr) {
        std::string names;
        for (const auto& member : t->members) names += (names.empty() ? "" : ", ") + member.name;
        return "'" + at + "' has no member '" + std::string(s) + "' (its members: " + names + ")";
      }
      at += (at.empty() ? "" : ".") + std::string(s);
      t = m->type.get();
      dims_used = 0;
    } else if (t->kind == Kind::Sequence || t->kind == Kind::Array) {
      std::size_t index = 0;
      if (!parse_index(s, index)) return "'" + at + "' is a list: '" + std::string(s) + "' is not an index";
      if (t->kind == Kind::Array && index >= t->dims[dims_used])
        return "'" + at + "' has " + std::to_string(t->dims[dims_used]) + " elements: no index " +
               std::to_string(index);
      if (t->kind == Kind::Sequence && t->bound > 0 && index >= t->bound)
        return "'" + at + "' holds at most " + std::to_string(t->bound) + " elements: no index " +
               std::to_string(index);
      at += "[" + std::to_string(index) + "]";
      if (t->kind == Kind::Array && ++dims_used < t->dims.size()) continue;
      t = t->element.get();
      dims_used = 0;
    } else {
      return "'" + at + "' has no members: '" + std::string(s) + "' goes past it";
    }
  }
  return "";
}

nlohmann::ordered_json select_field(const nlohmann::ordered_json& value, std::string_view path) {
  const nlohmann::ordered_json* v = find_field(value, path);
  return v ? *v : nlohmann::ordered_json();
}

}  // namespace mitori::dyn
