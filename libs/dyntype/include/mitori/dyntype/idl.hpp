// OMG IDL for run-time types: the writer produces the self-contained `omgidl` schema MCAP
// files carry (readable by Foxglove's @foxglove/omgidl-parser), the parser reads such a schema
// (or the project's own IDL, concatenated) back on a machine without the mesh.
#pragma once

#include "mitori/dyntype/type.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mitori::dyn {

// One IDL text defining `top` and everything it references, each struct and enum once and
// before its first use, inside `module` blocks that follow the scoped names. No preprocessor
// lines, no forward declarations, no leading `::` (Foxglove's parser has none of them).
// Arrays whose element is itself an array (or a sequence of arrays) get a typedef, so the
// nesting survives a round trip. Throws std::invalid_argument when `top` is not a Struct or
// Enum, when two different types share a name, or when the tree is deeper than kMaxTypeDepth.
std::string to_omgidl(const Type& top);

class ParseError : public std::runtime_error {
 public:
  ParseError(const std::string& message, std::size_t line, std::size_t column);
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }

 private:
  std::size_t line_;
  std::size_t column_;
};

// Parses `text` and returns the struct or enum named `top_level_type_name` (scoped, e.g.
// "mitori::common::Header"; a leading "::" is allowed; an unscoped name that matches exactly
// one type's last component is accepted too). The text must be self-contained: #include and
// #pragma lines are skipped. Throws ParseError ("line:column: expected ..., got ...") for
// syntax errors, unsupported constructs (union, map, bitset, wchar, ...) and unknown names.
TypeRef parse_omgidl(std::string_view text, std::string_view top_level_type_name);

}  // namespace mitori::dyn
