#include "mitori/dyntype/type.hpp"

#include <array>
#include <stdexcept>
#include <utility>

namespace mitori::dyn {

TypeRef primitive(Kind kind) {
  if (!is_primitive(kind)) {
    throw std::invalid_argument("mitori::dyn::primitive: " + std::string(kind_name(kind)) + " is not a primitive kind");
  }
  // Primitives are immutable and shared, so one instance per kind serves every type tree.
  static const std::array<TypeRef, 13> cache = [] {
    std::array<TypeRef, 13> c;
    for (std::size_t i = 0; i < c.size(); ++i) {
      auto t = std::make_shared<Type>();
      t->kind = static_cast<Kind>(i);
      c[i] = std::move(t);
    }
    return c;
  }();
  return cache[static_cast<std::size_t>(kind)];
}

TypeRef string_type(std::uint32_t bound) {
  auto t = std::make_shared<Type>();
  t->kind = Kind::String;
  t->bound = bound;
  return t;
}

TypeRef sequence_of(TypeRef element, std::uint32_t bound) {
  auto t = std::make_shared<Type>();
  t->kind = Kind::Sequence;
  t->element = std::move(element);
  t->bound = bound;
  return t;
}

TypeRef array_of(TypeRef element, std::vector<std::uint32_t> dims) {
  auto t = std::make_shared<Type>();
  t->kind = Kind::Array;
  t->element = std::move(element);
  t->dims = std::move(dims);
  return t;
}

TypeRef struct_type(std::string name, std::vector<Member> members, Extensibility extensibility) {
  bool all_zero = true;
  for (const auto& m : members) all_zero = all_zero && m.id == 0;
  if (all_zero) {
    for (std::size_t i = 0; i < members.size(); ++i) members[i].id = static_cast<std::uint32_t>(i);
  }
  auto t = std::make_shared<Type>();
  t->kind = Kind::Struct;
  t->name = std::move(name);
  t->extensibility = extensibility;
  t->members = std::move(members);
  return t;
}

TypeRef enum_type(std::string name, std::vector<Enumerator> enumerators, std::uint32_t bit_bound) {
  auto t = std::make_shared<Type>();
  t->kind = Kind::Enum;
  t->name = std::move(name);
  t->enumerators = std::move(enumerators);
  t->bit_bound = bit_bound;
  return t;
}

bool is_primitive(Kind kind) { return static_cast<int>(kind) <= static_cast<int>(Kind::Float64); }

bool is_plain(const Type& type) { return is_primitive(type.kind) || type.kind == Kind::Enum; }

std::size_t wire_size(const Type& type) {
  switch (type.kind) {
    case Kind::Bool:
    case Kind::Octet:
    case Kind::Char8:
    case Kind::Int8:
    case Kind::UInt8: return 1;
    case Kind::Int16:
    case Kind::UInt16: return 2;
    case Kind::Int32:
    case Kind::UInt32:
    case Kind::Float32: return 4;
    case Kind::Int64:
    case Kind::UInt64:
    case Kind::Float64: return 8;
    case Kind::Enum: return type.bit_bound <= 8 ? 1 : type.bit_bound <= 16 ? 2 : 4;
    default: return 0;
  }
}

std::string_view kind_name(Kind kind) {
  static constexpr std::array<std::string_view, 18> names = {
      "boolean", "octet",  "char",  "int8",   "uint8",  "int16", "uint16", "int32",    "uint32",
      "int64",   "uint64", "float", "double", "string", "enum",  "struct", "sequence", "array"};
  const auto i = static_cast<std::size_t>(kind);
  return i < names.size() ? names[i] : std::string_view("?");
}

namespace {

bool equal_at(const Type& a, const Type& b, int depth) {
  if (&a == &b) return true;
  if (depth > kMaxTypeDepth) return false;
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case Kind::String: return a.bound == b.bound;
    case Kind::Enum:
      if (a.name != b.name || a.bit_bound != b.bit_bound || a.extensibility != b.extensibility ||
          a.enumerators.size() != b.enumerators.size())
        return false;
      for (std::size_t i = 0; i < a.enumerators.size(); ++i) {
        if (a.enumerators[i].name != b.enumerators[i].name || a.enumerators[i].value != b.enumerators[i].value)
          return false;
      }
      return true;
    case Kind::Struct:
      if (a.name != b.name || a.extensibility != b.extensibility || a.members.size() != b.members.size()) return false;
      for (std::size_t i = 0; i < a.members.size(); ++i) {
        const Member& ma = a.members[i];
        const Member& mb = b.members[i];
        if (ma.name != mb.name || ma.key != mb.key || ma.optional != mb.optional) return false;
        if (a.extensibility == Extensibility::Mutable && ma.id != mb.id) return false;
        if (!ma.type || !mb.type) return ma.type == mb.type;
        if (!equal_at(*ma.type, *mb.type, depth + 1)) return false;
      }
      return true;
    case Kind::Sequence:
    case Kind::Array:
      if (a.bound != b.bound || a.dims != b.dims) return false;
      if (!a.element || !b.element) return a.element == b.element;
      return equal_at(*a.element, *b.element, depth + 1);
    default: return true;
  }
}

}  // namespace

bool equal(const Type& a, const Type& b) { return equal_at(a, b, 0); }

const Member* find_member(const Type& type, std::string_view name) {
  for (const auto& m : type.members) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const Enumerator* find_enumerator(const Type& type, std::int32_t value) {
  for (const auto& e : type.enumerators) {
    if (e.value == value) return &e;
  }
  return nullptr;
}

const Enumerator* find_enumerator(const Type& type, std::string_view name) {
  for (const auto& e : type.enumerators) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace mitori::dyn
