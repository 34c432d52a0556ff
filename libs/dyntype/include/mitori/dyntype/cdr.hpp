// XCDR1/XCDR2 samples of run-time types, to and from JSON.
//
// The payload always starts with the 4-byte RTPS encapsulation header (identifier, options);
// alignment counts from the byte after it, and so do the offsets in error messages.
// Decoding network bytes never throws and never allocates more than the payload can justify:
// every length is checked against the bytes left before anything is reserved, and type
// nesting is bounded by kMaxTypeDepth.
#pragma once

#include "mitori/dyntype/type.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mitori::dyn {

struct DecodeOptions {
  // Sequences and arrays longer than this become {"length", "head" (first 8), "min", "max"}
  // (min and max for numeric elements only), unless `full`.
  std::size_t array_summary_threshold = 64;
  bool full = false;
};

struct DecodeResult {
  nlohmann::ordered_json value;  // null when decoding failed
  std::string error;             // "field.path: what, at offset N"; empty on success
  std::size_t bytes_used = 0;    // including the 4-byte header
  bool ok() const { return error.empty(); }
};

// Enums decode to their enumerator's name (the number when it has none), char to a
// one-character string, absent optional members to null, members a mutable or appendable
// writer did not send to their defaults. Identifiers 0x0000..0x0003 select XCDR1, 0x0006..0x000b
// XCDR2; the low bit is little endian. Trailing bytes (the padding Cyclone adds) are ignored.
DecodeResult decode(const Type& type, std::span<const std::byte> payload, const DecodeOptions& options = {});

// A dotted path to an integer field (e.g. "header.seq"), resolved against a type once, so the
// recorder reads it at kHz rates without string compares: the walk stops at the field and
// skips everything before it without building values.
class FieldPath {
 public:
  // nullopt when the path does not name a struct member chain ending in an integer, boolean,
  // octet or enum field; `error` says why.
  static std::optional<FieldPath> compile(const Type& type, std::string_view dotted_path, std::string* error = nullptr);
  // nullopt when the payload is malformed, the field is absent (an optional or a mutable member
  // not sent) or its value is negative.
  std::optional<std::uint64_t> read(std::span<const std::byte> payload) const;

 private:
  const Type* root_ = nullptr;
  std::vector<std::size_t> members_;  // member indices, outermost first
};

std::optional<std::uint64_t> read_unsigned_field(const Type& type, std::span<const std::byte> payload,
                                                 std::string_view dotted_path);

// The instance a sample belongs to, from the type's key members (@key; a key member of struct
// type is keyed by that struct's own key members, or all of them if it marks none): what Cyclone
// computes from its generated descriptors, for samples that are carried as raw CDR. The key is
// canonical text (the key members' values as a JSON object), the same whatever encoding and
// byte order the writer chose, so two samples are one instance exactly when their texts match.
class InstanceKey {
 public:
  // nullopt when the type is not a struct with a key member.
  static std::optional<InstanceKey> compile(TypeRef type);
  // The key of a sample; with `key_only`, of a payload holding only the key members (what a
  // dispose or unregister carries). nullopt when the payload is malformed.
  std::optional<std::string> read(std::span<const std::byte> payload, bool key_only = false) const;
  const TypeRef& type() const { return type_; }

 private:
  struct Leaf {
    std::vector<std::size_t> members;  // member indices, outermost first
    std::vector<const std::string*> names;
  };
  TypeRef type_;
  TypeRef key_type_;  // the struct of the key members alone
  std::vector<Leaf> leaves_;
};

enum class Encoding { Xcdr1, Xcdr2 };

// XCDR1 for final types (what Cyclone 0.10.2 writes for them), XCDR2 otherwise.
Encoding default_encoding(const Type& type);

struct EncodeResult {
  std::vector<std::byte> bytes;  // encapsulation header included; empty on error
  std::string error;             // "field.path: what"
  bool ok() const { return error.empty(); }
};

// Little endian. XCDR1: identifier 0x0001 (0x0003, a parameter list, for a mutable top-level
// struct), options 0. XCDR2: 0x0007 / 0x0009 / 0x000b for final / appendable / mutable, the
// body padded to 4 bytes with the pad count in the options' low bits.
// Missing members take zero, empty or first-enumerator defaults (optional ones stay absent);
// unknown keys, wrong JSON types, out-of-range numbers, over-long bounded strings and
// sequences and wrong array lengths are errors naming the path. Enums take the name or the
// number, char a one-character string or a number, floats also "nan", "inf", "-inf".
EncodeResult encode(const Type& type, const nlohmann::ordered_json& value, Encoding encoding);

// The zero value decode gives a member that was not sent (arrays as long as their dims, but
// summarised beyond the threshold as decode would).
nlohmann::ordered_json default_value(const Type& type, const DecodeOptions& options = {});

}  // namespace mitori::dyn
