// Picking one field out of a decoded sample, for `mitori echo --field a.b`.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

#include "mitori/dyntype/type.hpp"

namespace mitori::dyn {

// `dotted_path` is "a.b.c"; array elements are "a.3.b" or "a[3].b". An index into a decoded
// summary ({"length", "head", ...}) finds the element when it is in "head".
// nullptr when any step is absent (a missing key, an index out of range, a malformed path).
const nlohmann::ordered_json* find_field(const nlohmann::ordered_json& value, std::string_view dotted_path);

// Empty when `dotted_path` names a field of `type` (array indices within its bounds); else
// what is wrong, naming the members that exist where the path went astray.
std::string field_problem(const Type& type, std::string_view dotted_path);

// The field's value, or null when absent.
nlohmann::ordered_json select_field(const nlohmann::ordered_json& value, std::string_view dotted_path);

}  // namespace mitori::dyn
