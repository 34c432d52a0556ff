// A run-time description of DDS data types: what `mitori echo` learns from the network
// (XTypes TypeObjects), what `mitori bag` reads back from an MCAP omgidl schema, and what the
// CDR decoder and encoder walk. Pure C++: no DDS headers, so tools without the mesh use it.
//
// Only what our tooling can show faithfully is modelled. Unions, maps, bitsets, bitmasks,
// wchar/wstring and long double are not: whoever builds a Type reports them instead of
// guessing a layout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mitori::dyn {

enum class Kind {
  Bool,
  Octet,
  Char8,
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float32,
  Float64,
  String,
  Enum,
  Struct,
  Sequence,
  Array
};
enum class Extensibility { Final, Appendable, Mutable };

struct Type;
using TypeRef = std::shared_ptr<const Type>;

struct Member {
  std::string name;
  TypeRef type;
  bool key = false;
  bool optional = false;
  std::uint32_t id = 0;  // the member id; only mutable structs put it on the wire
};

struct Enumerator {
  std::string name;
  std::int32_t value = 0;
};

struct Type {
  Kind kind = Kind::Int32;
  std::string name;  // fully scoped ("mitori::common::Header") for Struct and Enum, else empty
  Extensibility extensibility = Extensibility::Final;  // Struct (and Enum, for the IDL only)
  std::vector<Member> members;                         // Struct
  std::vector<Enumerator> enumerators;                 // Enum
  std::uint32_t bit_bound = 32;                        // Enum: 8, 16 or 32 bits on the wire
  TypeRef element;                                     // Sequence and Array
  std::uint32_t bound = 0;                             // Sequence and String; 0 = unbounded
  std::vector<std::uint32_t> dims;                     // Array, outermost first
};

TypeRef primitive(Kind kind);  // Bool .. Float64 only; throws std::invalid_argument otherwise
TypeRef string_type(std::uint32_t bound = 0);
TypeRef sequence_of(TypeRef element, std::uint32_t bound = 0);
TypeRef array_of(TypeRef element, std::vector<std::uint32_t> dims);
// Members whose ids are all 0 get sequential ids 0, 1, 2, ... (IDL's @autoid(SEQUENTIAL)), so a
// hand-built mutable struct has distinct ids without spelling them out.
TypeRef struct_type(std::string name, std::vector<Member> members, Extensibility extensibility = Extensibility::Final);
TypeRef enum_type(std::string name, std::vector<Enumerator> enumerators, std::uint32_t bit_bound = 32);

// Bool .. Float64: the fixed-size scalars.
bool is_primitive(Kind kind);
// Primitives and enums: what XCDR2 serializes without a DHEADER in a sequence or array.
bool is_plain(const Type& type);
// Bytes of a primitive on the wire (0 for anything else); enums depend on bit_bound.
std::size_t wire_size(const Type& type);
std::string_view kind_name(Kind kind);

// Structural equality: kinds, names, extensibility, members (name, key, optional, and the id
// of mutable members), enumerators, bounds and dims, recursively.
bool equal(const Type& a, const Type& b);

const Member* find_member(const Type& type, std::string_view name);
const Enumerator* find_enumerator(const Type& type, std::int32_t value);
const Enumerator* find_enumerator(const Type& type, std::string_view name);

// How deep the decoder, the encoder and the IDL writer follow nested types: deeper types are
// reported, never recursed into, so a hostile TypeObject cannot exhaust the stack.
inline constexpr int kMaxTypeDepth = 64;

}  // namespace mitori::dyn
