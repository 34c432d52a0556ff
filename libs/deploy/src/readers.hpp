// Readers of the deployment's own kinds of values, shared by the document, host and service
// parts: names and the files a deployment refers to.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "values.hpp"
#include "yaml_fields.hpp"

namespace mitori::deploy::detail {

// A single value that a rule accepts; the rule says why not, or nothing.
using Rule = std::function<std::optional<std::string>(const std::string&)>;
std::optional<std::string> read_checked(Problems& problems, const Value& value, const Rule& rule);
std::optional<std::string> read_name(Problems& problems, const Value& value, const NameRule& rule);

// Relative to the deployment file's folder, lexically normalised: the same file always reads
// as the same path in logs, whatever the working directory was.
std::filesystem::path resolve_path(const std::filesystem::path& folder, const std::string& text);
std::optional<std::filesystem::path> read_path(Problems& problems, const Value& value,
                                               const std::filesystem::path& folder);
// read_path, and the file must exist now: a typo should fail `deploy check`, not a service
// at 3 a.m. on another machine.
std::optional<std::filesystem::path> read_existing_file(Problems& problems, const Value& value,
                                                        const std::filesystem::path& folder);

}  // namespace mitori::deploy::detail
