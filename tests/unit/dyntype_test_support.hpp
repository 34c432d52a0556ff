// What the dyntype tests share: bytes written as hex, the scalar types, and the one struct
// whose Cyclone layout is known byte for byte.
#pragma once

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "mitori/dyntype/type.hpp"

namespace mitori::dyn::test {

// "00 01 00 00  2a ..." -> bytes; whitespace is for the reader only.
inline std::vector<std::byte> hex(const std::string& text) {
  std::vector<std::byte> out;
  std::istringstream in(text);
  std::string b;
  while (in >> b) out.push_back(static_cast<std::byte>(std::stoul(b, nullptr, 16)));
  return out;
}

inline const TypeRef u8 = primitive(Kind::UInt8);
inline const TypeRef u16 = primitive(Kind::UInt16);
inline const TypeRef i16 = primitive(Kind::Int16);
inline const TypeRef u32 = primitive(Kind::UInt32);
inline const TypeRef i32 = primitive(Kind::Int32);
inline const TypeRef i64 = primitive(Kind::Int64);
inline const TypeRef f32 = primitive(Kind::Float32);
inline const TypeRef f64 = primitive(Kind::Float64);

// Cyclone's own layout of this type (XCDR1 little endian) is the ground truth of both the
// decoder and the encoder tests.
inline TypeRef h_type() { return struct_type("H", {{"stamp_ns", i64}, {"seq", u32}, {"frame_id", string_type()}}); }

}  // namespace mitori::dyn::test
