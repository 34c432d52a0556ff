#include "readers.hpp"

#include <system_error>

namespace mitori::deploy::detail {

namespace fs = std::filesystem;

std::optional<std::string> read_checked(Problems& problems, const Value& value, const Rule& rule) {
  const auto text = read_scalar(problems, value);
  if (!text) return std::nullopt;
  if (const auto why = rule(*text)) {
    bad_value(problems, value, *why);
    return std::nullopt;
  }
  return text;
}

std::optional<std::string> read_name(Problems& problems, const Value& value, const NameRule& rule) {
  return read_checked(problems, value, [&rule](const std::string& name) { return name_problem(name, rule); });
}

fs::path resolve_path(const fs::path& folder, const std::string& text) {
  const fs::path path(text);
  return (path.is_absolute() ? path : folder / path).lexically_normal();
}

std::optional<fs::path> read_path(Problems& problems, const Value& value, const fs::path& folder) {
  const auto text = read_scalar(problems, value);
  if (!text) return std::nullopt;
  if (text->empty()) {
    bad_value(problems, value, "a path cannot be empty (leave the key out instead)");
    return std::nullopt;
  }
  return resolve_path(folder, *text);
}

std::optional<fs::path> read_existing_file(Problems& problems, const Value& value, const fs::path& folder) {
  const auto path = read_path(problems, value, folder);
  if (!path) return std::nullopt;
  std::error_code error;
  const auto status = fs::status(*path, error);
  if (!fs::exists(status)) {
    bad_value(problems, value, "no such file (" + path->string() + ")");
    return std::nullopt;
  }
  if (!fs::is_regular_file(status)) {
    bad_value(problems, value, "not a file (" + path->string() + ")");
    return std::nullopt;
  }
  return path;
}

}  // namespace mitori::deploy::detail
