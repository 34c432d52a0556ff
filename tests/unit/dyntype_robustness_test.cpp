// Bytes from the network are hostile until proven otherwise: no input may crash the decoder,
// throw, or make it allocate beyond what the payload justifies.
#include <gtest/gtest.h>

#include "mitori/dyntype/cdr.hpp"
#include "mitori/dyntype/idl.hpp"

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace mitori::dyn {
namespace {

using json = nlohmann::ordered_json;

std::vector<TypeRef> sample_types() {
  auto e = enum_type("m::E", {{"A", 0}, {"B", 7}}, 16);
  auto inner =
      struct_type("m::In", {{"v", array_of(primitive(Kind::Float32), {2, 2})}, {"t", sequence_of(string_type(4), 3)}},
                  Extensibility::Appendable);
  Member opt{"opt", primitive(Kind::Float64), false, true};
  Member mid{"mid", primitive(Kind::UInt32)};
  mid.id = 3;
  Member ms{"ms", sequence_of(inner)};
  ms.id = 9;
  auto mut = struct_type("m::Mu", {mid, ms}, Extensibility::Mutable);
  auto all = struct_type("m::All", {{"b", primitive(Kind::Bool)},
                                    {"c", primitive(Kind::Char8)},
                                    {"i64", primitive(Kind::Int64)},
                                    {"s", string_type()},
                                    {"e", e},
                                    {"in", inner},
                                    {"ins", sequence_of(inner)},
                                    {"mu", mut},
                                    {"aa", array_of(array_of(primitive(Kind::UInt16), {2}), {2})},
                                    {"es", sequence_of(e)},
                                    opt,
                                    {"empty", sequence_of(struct_type("m::Z", {}))}});
  return {all, mut};
}

json sample_value() {
  return json::parse(R"({"b":true,"c":"x","i64":-5,"s":"hello","e":"B",
      "in":{"v":[[1,2],[3,4]],"t":["ab","cdef"]},
      "ins":[{"v":[[0,0],[0,0]],"t":[]},{"v":[[5,6],[7,8]],"t":["x"]}],
      "mu":{"mid":4,"ms":[{"v":[[1,1],[1,1]],"t":["q"]}]},
      "aa":[[1,2],[3,4]],"es":["A","B","B"],"opt":0.5,"empty":[{},{}]})");
}

void decode_everything(const Type& t, std::span<const std::byte> bytes) {
  for (bool full : {false, true}) {
    DecodeOptions o;
    o.full = full;
    o.array_summary_threshold = 1;
    const DecodeResult r = decode(t, bytes, o);
    if (r.ok()) {
      EXPECT_NO_THROW((void)r.value.dump());
    } else {
      EXPECT_TRUE(r.value.is_null());
      EXPECT_FALSE(r.error.empty());
    }
  }
  if (t.kind == Kind::Struct && !t.members.empty()) {
    (void)read_unsigned_field(t, bytes, t.members.back().name);
    (void)read_unsigned_field(t, bytes, t.members.front().name);
  }
}

TEST(DyntypeRobustness, EveryTruncationOfAValidSampleFailsCleanly) {
  const auto types = sample_types();
  for (Encoding enc : {Encoding::Xcdr1, Encoding::Xcdr2}) {
    const auto r = encode(*types[0], sample_value(), enc);
    ASSERT_TRUE(r.ok()) << r.error;
    const auto full = decode(*types[0], r.bytes);
    ASSERT_TRUE(full.ok()) << full.error;
    for (std::size_t n = 0; n < r.bytes.size(); ++n) {
      SCOPED_TRACE(n);
      const std::span<const std::byte> cut(r.bytes.data(), n);
      decode_everything(*types[0], cut);
      // A cut inside the body never passes for the whole sample (trailing padding aside).
      if (n < full.bytes_used) {
        EXPECT_FALSE(decode(*types[0], cut).ok());
      }
    }
  }
}

TEST(DyntypeRobustness, RandomAndMutatedBytesNeverCrash) {
  const auto types = sample_types();
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  for (Encoding enc : {Encoding::Xcdr1, Encoding::Xcdr2}) {
    const auto valid = encode(*types[0], sample_value(), enc).bytes;
    for (int iter = 0; iter < 3000; ++iter) {
      std::vector<std::byte> b = valid;
      const int flips = 1 + iter % 4;
      for (int f = 0; f < flips; ++f) {
        const std::size_t at = 4 + static_cast<std::size_t>(rng()) % (b.size() - 4);
        b[at] = static_cast<std::byte>(byte(rng));
      }
      decode_everything(*types[0], b);
      decode_everything(*types[1], b);
    }
  }
  for (int iter = 0; iter < 3000; ++iter) {
    std::vector<std::byte> b(static_cast<std::size_t>(rng() % 200));
    for (auto& x : b) x = static_cast<std::byte>(byte(rng));
    if (b.size() >= 2) {
      b[0] = std::byte{0};
      b[1] = static_cast<std::byte>(rng() % 12);
    }
    for (const auto& t : types) decode_everything(*t, b);
  }
}

TEST(DyntypeRobustness, HugeLengthsAreRejectedBeforeAllocating) {
  // A sequence of empty structs takes no bytes per element: its count is capped instead.
  auto z = struct_type("S", {{"z", sequence_of(struct_type("Z", {}))}});
  const std::vector<std::byte> b = {std::byte{0},    std::byte{1},    std::byte{0},    std::byte{0},
                                    std::byte{0xff}, std::byte{0xff}, std::byte{0xff}, std::byte{0xff}};
  const auto r = decode(*z, b);
  EXPECT_NE(r.error.find("4294967295 elements of a type that takes no bytes"), std::string::npos) << r.error;
  // An array type whose size alone exceeds the payload.
  auto a = struct_type("A", {{"a", array_of(primitive(Kind::Float64), {100000, 100000})}});
  EXPECT_FALSE(decode(*a, b).ok());
  auto s = struct_type("A", {{"a", array_of(string_type(), {1000000000})}});
  EXPECT_FALSE(decode(*s, b).ok());
}

TEST(DyntypeRobustness, DeepTypesAreRefused) {
  TypeRef t = primitive(Kind::UInt8);
  for (int i = 0; i < 200; ++i) t = struct_type("D", {{"d", t}});
  const std::vector<std::byte> b(64, std::byte{0});
  std::vector<std::byte> payload = {std::byte{0}, std::byte{1}, std::byte{0}, std::byte{0}};
  payload.insert(payload.end(), b.begin(), b.end());
  const auto r = decode(*t, payload);
  EXPECT_NE(r.error.find("nested deeper"), std::string::npos) << r.error;
  EXPECT_FALSE(encode(*t, json::object(), Encoding::Xcdr1).ok());
  EXPECT_THROW(to_omgidl(*t), std::invalid_argument);
}

TEST(DyntypeRobustness, GarbageIdlThrowsParseErrorOnly) {
  std::mt19937 rng(7);
  const std::string alphabet = "module struct enum typedef const sequence<> string{};[]()@:=,0123 x y\n/*//#";
  for (int iter = 0; iter < 2000; ++iter) {
    std::string text;
    const std::size_t n = rng() % 80;
    for (std::size_t i = 0; i < n; ++i) text += alphabet[rng() % alphabet.size()];
    try {
      (void)parse_omgidl(text, "x");
    } catch (const ParseError&) {}
  }
}

}  // namespace
}  // namespace mitori::dyn
