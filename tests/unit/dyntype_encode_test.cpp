#include <gtest/gtest.h>

#include "dyntype_test_support.hpp"
#include "mitori/dyntype/cdr.hpp"
#include "mitori/dyntype/idl.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace mitori::dyn {
namespace {

using json = nlohmann::ordered_json;

using namespace test;

TEST(DyntypeEncode, MatchesCycloneXcdr1Bytes) {
  const auto r =
      encode(*h_type(), {{"stamp_ns", 0x0102030405060708}, {"seq", 42}, {"frame_id", "map"}}, Encoding::Xcdr1);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.bytes, hex("00 01 00 00  08 07 06 05 04 03 02 01  2a 00 00 00  04 00 00 00 6d 61 70 00"));
  EXPECT_EQ(default_encoding(*h_type()), Encoding::Xcdr1);
}

TEST(DyntypeEncode, Xcdr2HeadersAndPadding) {
  auto p = struct_type("P", {{"x", primitive(Kind::Int16)}, {"y", primitive(Kind::Int8)}});
  auto s = struct_type("S", {{"ps", sequence_of(p)}});
  const auto r = encode(*s, {{"ps", {{{"x", 1}, {"y", 2}}, {{"x", 3}, {"y", 4}}}}}, Encoding::Xcdr2);
  ASSERT_TRUE(r.ok()) << r.error;
  // 15 bytes of body, padded to 16; the options say one byte of padding.
  EXPECT_EQ(r.bytes, hex("00 07 00 01  0b 00 00 00  02 00 00 00  01 00 02 00 03 00 04  00"));
  auto ap = struct_type("AP", {{"a", u32}, {"b", u16}}, Extensibility::Appendable);
  EXPECT_EQ(default_encoding(*ap), Encoding::Xcdr2);
  EXPECT_EQ(encode(*ap, {{"a", 10}, {"b", 11}}, Encoding::Xcdr2).bytes,
            hex("00 09 00 02  06 00 00 00 0a 00 00 00 0b 00 00 00"));
  EXPECT_EQ(encode(*ap, {{"a", 10}, {"b", 11}}, Encoding::Xcdr1).bytes, hex("00 01 00 00  0a 00 00 00 0b 00"));
}

TypeRef mutable_type() {
  Member a{"a", u32, true};
  a.id = 1;
  Member s{"s", string_type()};
  s.id = 2;
  Member c{"c", u16};
  c.id = 3;
  Member o{"o", i32, false, true};
  o.id = 4;
  return struct_type("MU", {a, s, c, o}, Extensibility::Mutable);
}

TEST(DyntypeEncode, MutableMembersGetEmheaders) {
  const auto r = encode(*mutable_type(), {{"a", 5}, {"s", "hi"}}, Encoding::Xcdr2);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.bytes, hex("00 0b 00 02  1e 00 00 00"
                         "  01 00 00 a0 05 00 00 00"                          // key: must understand
                         "  02 00 00 40 07 00 00 00 03 00 00 00 68 69 00 00"  // NEXTINT, then the string
                         "  03 00 00 10 00 00 00 00"));                       // c default; o absent
  const auto back = decode(*mutable_type(), r.bytes);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.value, json::parse(R"({"a":5,"s":"hi","c":0,"o":null})"));
  const auto pl = encode(*mutable_type(), {{"a", 5}, {"o", -1}}, Encoding::Xcdr1);
  ASSERT_TRUE(pl.ok()) << pl.error;
  EXPECT_EQ(pl.bytes, hex("00 03 00 00  01 40 04 00 05 00 00 00  02 00 08 00 01 00 00 00 00 00 00 00"
                          "  03 00 04 00 00 00 00 00  04 00 04 00 ff ff ff ff  02 3f 00 00"));
  const auto pl_back = decode(*mutable_type(), pl.bytes);
  ASSERT_TRUE(pl_back.ok()) << pl_back.error;
  EXPECT_EQ(pl_back.value, json::parse(R"({"a":5,"s":"","c":0,"o":-1})"));
}

TEST(DyntypeEncode, RoundTripsEveryKindInBothEncodings) {
  auto e = enum_type("m::E", {{"A", 0}, {"B", 7}}, 16);
  auto inner = struct_type("m::In", {{"v", array_of(f32, {2, 2})}, {"t", sequence_of(string_type(4), 3)}},
                           Extensibility::Appendable);
  Member opt{"opt", f64, false, true};
  auto t = struct_type("m::All", {{"b", primitive(Kind::Bool)},
                                  {"o", primitive(Kind::Octet)},
                                  {"c", primitive(Kind::Char8)},
                                  {"i8", primitive(Kind::Int8)},
                                  {"u8", u8},
                                  {"i16", primitive(Kind::Int16)},
                                  {"u16", u16},
                                  {"i32", i32},
                                  {"u32", u32},
                                  {"i64", i64},
                                  {"u64", primitive(Kind::UInt64)},
                                  {"f", f32},
                                  {"d", f64},
                                  {"s", string_type()},
                                  {"e", e},
                                  {"in", inner},
                                  {"ins", sequence_of(inner)},
                                  {"aa", array_of(array_of(u16, {2}), {2})},
                                  {"es", sequence_of(e)},
                                  opt});
  const json v = json::parse(R"({"b":true,"o":255,"c":"é","i8":-128,"u8":200,"i16":-32768,"u16":65535,
      "i32":-2147483648,"u32":4294967295,"i64":-9223372036854775808,"u64":18446744073709551615,
      "f":1.5,"d":-2.25,"s":"héllo","e":"B","in":{"v":[[1,2],[3,4]],"t":["ab","cdef"]},
      "ins":[{"v":[[0,0],[0,0]],"t":[]},{"v":[[5,6],[7,8]],"t":["x"]}],"aa":[[1,2],[3,4]],"es":["A","B","B"],
      "opt":0.5})");
  for (Encoding enc : {Encoding::Xcdr1, Encoding::Xcdr2}) {
    SCOPED_TRACE(enc == Encoding::Xcdr1 ? "xcdr1" : "xcdr2");
    const auto r = encode(*t, v, enc);
    ASSERT_TRUE(r.ok()) << r.error;
    const auto back = decode(*t, r.bytes);
    ASSERT_TRUE(back.ok()) << back.error;
    EXPECT_EQ(back.value, v);
    json no_opt = v;
    no_opt["opt"] = nullptr;
    const auto r2 = encode(*t, no_opt, enc);
    ASSERT_TRUE(r2.ok()) << r2.error;
    EXPECT_EQ(decode(*t, r2.bytes).value, no_opt);
    // Missing members take defaults.
    const auto d = encode(*t, json::object(), enc);
    ASSERT_TRUE(d.ok()) << d.error;
    const auto dv = decode(*t, d.bytes);
    ASSERT_TRUE(dv.ok()) << dv.error;
    EXPECT_EQ(dv.value["e"], "A");
    EXPECT_EQ(dv.value["in"]["v"], json::parse("[[0,0],[0,0]]"));
    EXPECT_TRUE(dv.value["opt"].is_null());
  }
  // Enums by number, floats by name.
  const auto n = encode(*struct_type("N", {{"e", e}, {"f", f64}}), {{"e", 7}, {"f", "-inf"}}, Encoding::Xcdr2);
  ASSERT_TRUE(n.ok()) << n.error;
  EXPECT_EQ(n.bytes, hex("00 07 00 00  07 00 00 00  00 00 00 00 00 00 f0 ff"));
}

void expect_encode_error(const Type& t, const json& v, const std::string& error) {
  const auto r = encode(t, v, Encoding::Xcdr1);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.bytes.empty());
  EXPECT_EQ(r.error, error);
}

TEST(DyntypeEncode, ErrorsNameThePath) {
  auto e = enum_type("E", {{"A", 0}, {"B", 1}});
  auto inner = struct_type("In", {{"frame_id", string_type(4)}, {"j", array_of(f64, {3})}});
  auto t = struct_type("T", {{"header", inner},
                             {"u", u8},
                             {"e", e},
                             {"q", sequence_of(u8, 2)},
                             {"f", f32},
                             {"c", primitive(Kind::Char8)},
                             {"b", primitive(Kind::Bool)}});
  expect_encode_error(*t, {{"nope", 1}}, "nope: no such member in T");
  expect_encode_error(*t, {{"header", {{"x", 1}}}}, "header.x: no such member in In");
  expect_encode_error(*t, {{"header", {{"frame_id", "toolong"}}}},
                      "header.frame_id: string of 7 bytes exceeds its bound 4");
  expect_encode_error(*t, {{"header", {{"frame_id", 3}}}}, "header.frame_id: expected a string, got an integer");
  expect_encode_error(*t, {{"header", {{"j", {1, 2}}}}}, "header.j: expected 3 elements, got 2");
  expect_encode_error(*t, {{"header", {{"j", {1, "x", 3}}}}},
                      "header.j[1]: expected a number (or \"nan\", \"inf\", \"-inf\"), got \"x\"");
  expect_encode_error(*t, {{"u", 256}}, "u: 256 is out of the uint8 range");
  expect_encode_error(*t, {{"u", -1}}, "u: -1 is out of the uint8 range");
  expect_encode_error(*t, {{"u", 1.5}}, "u: expected an integer, got 1.5");
  expect_encode_error(*t, {{"u", "1"}}, "u: expected an integer, got a string");
  expect_encode_error(*t, {{"e", "C"}}, "e: 'C' is not an enumerator of E");
  expect_encode_error(*t, {{"e", 2}}, "e: 2 is not a value of E");
  expect_encode_error(*t, {{"q", {1, 2, 3}}}, "q: sequence of 3 elements exceeds its bound 2");
  expect_encode_error(*t, {{"q", {1, 300}}}, "q[1]: 300 is out of the uint8 range");
  expect_encode_error(*t, {{"f", 1e300}}, "f: 1e+300 is out of the float range");
  expect_encode_error(*t, {{"c", "ab"}}, "c: expected one character of Latin-1, got \"ab\"");
  expect_encode_error(*t, {{"b", 1}}, "b: expected a boolean, got an integer");
  expect_encode_error(*t, json::array(), "<top>: expected an object, got an array");
  EXPECT_TRUE(encode(*t, {{"u", 2.0}, {"e", "B"}}, Encoding::Xcdr1).ok());
}

TEST(DyntypeEncode, ProjectTypesFromTheirIdl) {
  const auto dir = std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "idl";
  std::string idl;
  for (const char* f : {"common.idl", "sensing.idl"}) {
    std::ifstream in(dir / f);
    std::stringstream s;
    s << in.rdbuf();
    idl += s.str();
  }
  const TypeRef frame = parse_omgidl(idl, "mitori::sensing::DepthFrame");
  const json v = {{"camera_id", "cam0"},
                  {"header", {{"stamp_ns", 1700000000000000000}, {"seq", 7}, {"frame_id", "optical"}}},
                  {"width", 2},
                  {"height", 1},
                  {"depth", {1000, 1001}}};
  const auto r = encode(*frame, v, Encoding::Xcdr1);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(read_unsigned_field(*frame, r.bytes, "header.seq"), 7u);
  const auto back = decode(*frame, r.bytes);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.value["depth"], json({1000, 1001}));
  EXPECT_EQ(back.value["intrinsics"]["fx"], 0.0);
  EXPECT_EQ(back.bytes_used, r.bytes.size());
}

}  // namespace
}  // namespace mitori::dyn
