#include <gtest/gtest.h>

#include "dyntype_test_support.hpp"
#include "mitori/dyntype/cdr.hpp"

#include <sstream>

namespace mitori::dyn {
namespace {

using json = nlohmann::ordered_json;

using namespace test;

const char* kH = "00 01 00 00  08 07 06 05 04 03 02 01  2a 00 00 00  04 00 00 00 6d 61 70 00";

TEST(DyntypeDecode, CycloneFinalStructXcdr1) {
  const auto r = decode(*h_type(), hex(kH));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json({{"stamp_ns", 0x0102030405060708}, {"seq", 42}, {"frame_id", "map"}}));
  EXPECT_EQ(r.bytes_used, 24u);
}

TypeRef aligned_type() { return struct_type("A", {{"a", primitive(Kind::Octet)}, {"b", i64}, {"c", u16}, {"d", i32}}); }

TEST(DyntypeDecode, Xcdr1AlignsEightBytePrimitivesToEightXcdr2ToFour) {
  const json expected = {{"a", 1}, {"b", -2}, {"c", 3}, {"d", 4}};
  const auto v1 = decode(*aligned_type(), hex("00 01 00 00  01 00 00 00 00 00 00 00  fe ff ff ff ff ff ff ff"
                                              "  03 00 00 00  04 00 00 00"));
  ASSERT_TRUE(v1.ok()) << v1.error;
  EXPECT_EQ(v1.value, expected);
  EXPECT_EQ(v1.bytes_used, 28u);
  const auto v2 = decode(*aligned_type(), hex("00 07 00 00  01 00 00 00  fe ff ff ff ff ff ff ff"
                                              "  03 00 00 00  04 00 00 00"));
  ASSERT_TRUE(v2.ok()) << v2.error;
  EXPECT_EQ(v2.value, expected);
  EXPECT_EQ(v2.bytes_used, 24u);
}

TEST(DyntypeDecode, BigEndian) {
  const json expected = {{"a", 1}, {"b", -2}, {"c", 3}, {"d", 4}};
  const auto v1 = decode(*aligned_type(), hex("00 00 00 00  01 00 00 00 00 00 00 00  ff ff ff ff ff ff ff fe"
                                              "  00 03 00 00  00 00 00 04"));
  ASSERT_TRUE(v1.ok()) << v1.error;
  EXPECT_EQ(v1.value, expected);
  const auto v2 = decode(*aligned_type(), hex("00 06 00 00  01 00 00 00  ff ff ff ff ff ff ff fe"
                                              "  00 03 00 00  00 00 00 04"));
  ASSERT_TRUE(v2.ok()) << v2.error;
  EXPECT_EQ(v2.value, expected);
  auto h = decode(*h_type(), hex("00 00 00 00  01 02 03 04 05 06 07 08  00 00 00 2a  00 00 00 04 6d 61 70 00"));
  ASSERT_TRUE(h.ok()) << h.error;
  EXPECT_EQ(h.value["seq"], 42);
  EXPECT_EQ(h.value["stamp_ns"], 0x0102030405060708);
  auto f = decode(*struct_type("F", {{"f", primitive(Kind::Float32)}, {"d", primitive(Kind::Float64)}}),
                  hex("00 00 00 00  3f c0 00 00 00 00 00 00  40 09 21 fb 54 44 2d 18"));
  ASSERT_TRUE(f.ok()) << f.error;
  EXPECT_EQ(f.value["f"], 1.5);
  EXPECT_DOUBLE_EQ(f.value["d"].get<double>(), 3.141592653589793);
}

TypeRef point() { return struct_type("P", {{"x", i16}, {"y", primitive(Kind::Int8)}}); }

TEST(DyntypeDecode, NestedStructsAndSequencesOfStructs) {
  auto t = struct_type("T", {{"ps", sequence_of(point())}, {"h", h_type()}});
  const auto v1 = decode(*t, hex("00 01 00 00  02 00 00 00  01 00 02 00 03 00 04  00 00 00 00 00"
                                 "  08 07 06 05 04 03 02 01  2a 00 00 00  01 00 00 00 00"));
  ASSERT_TRUE(v1.ok()) << v1.error;
  EXPECT_EQ(v1.value["ps"], json::parse(R"([{"x":1,"y":2},{"x":3,"y":4}])"));
  EXPECT_EQ(v1.value["h"]["frame_id"], "");
  // XCDR2: a DHEADER before a sequence of non-primitive elements.
  auto s = struct_type("S", {{"ps", sequence_of(point())}, {"tail", u8}});
  const auto v2 = decode(*s, hex("00 07 00 00  0b 00 00 00  02 00 00 00  01 00 02 00 03 00 04  09"));
  ASSERT_TRUE(v2.ok()) << v2.error;
  EXPECT_EQ(v2.value["ps"][1]["y"], 4);
  EXPECT_EQ(v2.value["tail"], 9);
  // Sequences of primitives and enums have none.
  auto e = enum_type("E", {{"A", 0}, {"B", 1}});
  auto q = struct_type("Q", {{"s", sequence_of(u16)}, {"e", sequence_of(e)}});
  const auto v3 = decode(*q, hex("00 07 00 00  02 00 00 00 05 00 06 00  01 00 00 00 01 00 00 00"));
  ASSERT_TRUE(v3.ok()) << v3.error;
  EXPECT_EQ(v3.value, json::parse(R"({"s":[5,6],"e":["B"]})"));
}

TEST(DyntypeDecode, ArraysOfArrays) {
  const char* six = "01 00 02 00 03 00 04 00 05 00 06 00";
  const json expected = json::parse("[[1,2,3],[4,5,6]]");
  auto flat = struct_type("A", {{"m", array_of(i16, {2, 3})}});
  auto nested = struct_type("A", {{"m", array_of(array_of(i16, {3}), {2})}});
  for (const char* enc : {"00 01 00 00 ", "00 07 00 00 "}) {
    const auto r = decode(*flat, hex(std::string(enc) + six));
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.value["m"], expected);
  }
  const auto r1 = decode(*nested, hex(std::string("00 01 00 00 ") + six));
  ASSERT_TRUE(r1.ok()) << r1.error;
  EXPECT_EQ(r1.value["m"], expected);
  // In XCDR2 the outer array's elements are arrays, not primitives: DHEADER first.
  const auto r2 = decode(*nested, hex(std::string("00 07 00 00 0c 00 00 00 ") + six));
  ASSERT_TRUE(r2.ok()) << r2.error;
  EXPECT_EQ(r2.value["m"], expected);
  auto strings = struct_type("S", {{"s", array_of(string_type(), {2})}});
  const auto r3 = decode(*strings, hex("00 07 00 00  0f 00 00 00  02 00 00 00 61 00 00 00  03 00 00 00 62 63 00"));
  ASSERT_TRUE(r3.ok()) << r3.error;
  EXPECT_EQ(r3.value["s"], json::parse(R"(["a","bc"])"));
}

TEST(DyntypeDecode, BoundedStrings) {
  auto t = struct_type("S", {{"s", string_type(3)}});
  EXPECT_EQ(decode(*t, hex("00 01 00 00  04 00 00 00 61 62 63 00")).value["s"], "abc");
  const auto r = decode(*t, hex("00 01 00 00  05 00 00 00 61 62 63 64 00"));
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error, "s: string length 4 exceeds its bound 3 at offset 0");
  EXPECT_FALSE(decode(*t, hex("00 01 00 00  03 00 00 00 61 62 63")).ok());  // no NUL
  // Invalid UTF-8 is replaced, so the JSON can always be printed.
  const auto u = decode(*struct_type("S", {{"s", string_type()}}), hex("00 01 00 00  03 00 00 00 ff 41 00"));
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u.value["s"],
            "\xef\xbf\xbd"
            "A");
  EXPECT_NO_THROW((void)u.value.dump());
}

TEST(DyntypeDecode, EnumsRespectBitBoundInXcdr2) {
  const std::vector<Enumerator> es = {{"A", 0}, {"B", 1}};
  auto e8 = struct_type("S", {{"e", enum_type("E", es, 8)}, {"u", u8}});
  auto e16 = struct_type("S", {{"e", enum_type("E", es, 16)}, {"u", u8}});
  auto e32 = struct_type("S", {{"e", enum_type("E", es)}, {"u", u8}});
  EXPECT_EQ(decode(*e8, hex("00 07 00 00  01 07")).value, json({{"e", "B"}, {"u", 7}}));
  EXPECT_EQ(decode(*e16, hex("00 07 00 00  01 00 07")).value, json({{"e", "B"}, {"u", 7}}));
  EXPECT_EQ(decode(*e32, hex("00 01 00 00  01 00 00 00 07")).value, json({{"e", "B"}, {"u", 7}}));
  // A value the type does not name is shown as the number.
  EXPECT_EQ(decode(*e32, hex("00 01 00 00  05 00 00 00 07")).value["e"], 5);
}

TEST(DyntypeDecode, BooleansAndChars) {
  auto t = struct_type("S", {{"b", primitive(Kind::Bool)}, {"c", primitive(Kind::Char8)}});
  EXPECT_EQ(decode(*t, hex("00 01 00 00 01 41")).value, json({{"b", true}, {"c", "A"}}));
  const auto r = decode(*t, hex("00 01 00 00 02 41"));
  EXPECT_EQ(r.error, "b: boolean value 2 is neither 0 nor 1 at offset 0");
}

TypeRef appendable() { return struct_type("AP", {{"a", u32}, {"b", u16}}, Extensibility::Appendable); }

TEST(DyntypeDecode, AppendableStructsHaveADheader) {
  auto outer = struct_type("O", {{"ap", appendable()}, {"z", u8}});
  auto r = decode(*outer, hex("00 07 00 00  06 00 00 00 0a 00 00 00 0b 00  05"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"ap":{"a":10,"b":11},"z":5})"));
  // An older writer without b: b takes its default.
  r = decode(*outer, hex("00 07 00 00  04 00 00 00 0a 00 00 00  05"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"ap":{"a":10,"b":0},"z":5})"));
  // A newer writer with a member we do not know: skipped by its length.
  r = decode(*outer, hex("00 07 00 00  0c 00 00 00 0a 00 00 00 0b 00 00 00 ff ff ff ff  05"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"ap":{"a":10,"b":11},"z":5})"));
  // XCDR1 appendable is laid out like final.
  r = decode(*appendable(), hex("00 01 00 00  0a 00 00 00 0b 00"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"a":10,"b":11})"));
  r = decode(*appendable(), hex("00 09 00 00  0a 00 00 00 0a 00 00 00 0b 00"));
  EXPECT_NE(r.error.find("DHEADER length 10 exceeds the 6 bytes left at offset 0"), std::string::npos) << r.error;
}

TypeRef mutable_type() {
  Member a{"a", u32};
  a.id = 1;
  Member s{"s", string_type()};
  s.id = 2;
  Member c{"c", u16};
  c.id = 3;
  Member o{"o", i32, false, true};
  o.id = 4;
  Member q{"q", sequence_of(u32)};
  q.id = 5;
  return struct_type("MU", {a, s, c, o, q}, Extensibility::Mutable);
}

TEST(DyntypeDecode, MutableStructsXcdr2) {
  // c (LC 1), an unknown id 9 (LC 2, skipped), s (LC 4 with NEXTINT), q (LC 6: NEXTINT is the
  // sequence length), in the writer's order; a and o are not sent.
  const auto r = decode(*mutable_type(), hex("00 0b 00 00  30 00 00 00"
                                             "  03 00 00 10 07 00 00 00"
                                             "  09 00 00 20 de ad be ef"
                                             "  02 00 00 40 07 00 00 00 03 00 00 00 68 69 00 00"
                                             "  05 00 00 60 02 00 00 00 0b 00 00 00 0c 00 00 00"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"a":0,"s":"hi","c":7,"o":null,"q":[11,12]})"));
  EXPECT_EQ(r.bytes_used, 4u + 4u + 48u);
  // An unknown member flagged must-understand cannot be skipped.
  const auto m = decode(*mutable_type(), hex("00 0b 00 00  08 00 00 00  09 00 00 a0 de ad be ef"));
  EXPECT_EQ(m.error, "<top>: unknown must-understand member id 9 (EMHEADER 0xa0000009) at offset 8");
  // A member claiming more bytes than the struct has.
  const auto l = decode(*mutable_type(), hex("00 0b 00 00  0c 00 00 00  02 00 00 40 ff 00 00 00 00 00 00 00"));
  EXPECT_NE(l.error.find("member id 2 length 255 exceeds the 4 bytes left"), std::string::npos) << l.error;
}

TEST(DyntypeDecode, MutableStructsXcdr1ParameterList) {
  const auto r = decode(*mutable_type(), hex("00 03 00 00  01 00 04 00 05 00 00 00  03 40 04 00 09 00 00 00"
                                             "  07 00 04 00 ff ff ff ff  02 3f 00 00"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"a":5,"s":"","c":9,"o":null,"q":[]})"));
}

TEST(DyntypeDecode, OptionalMembers) {
  Member o{"o", primitive(Kind::Float64), false, true};
  o.id = 1;
  Member z{"z", u8};
  z.id = 2;
  auto t = struct_type("O", {{"a", u8}, o, z});
  // XCDR2: a presence byte.
  auto r = decode(*t, hex("00 07 00 00  01 01 00 00 00 00 00 00 00 00 f8 3f 02"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"a":1,"o":1.5,"z":2})"));
  r = decode(*t, hex("00 07 00 00  01 00 02"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"a":1,"o":null,"z":2})"));
  // XCDR1: a parameter header; the value's alignment restarts after it.
  r = decode(*t, hex("00 01 00 00  01 00 00 00  01 00 08 00  00 00 00 00 00 00 f8 3f  02"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"a":1,"o":1.5,"z":2})"));
  r = decode(*t, hex("00 01 00 00  01 00 00 00  01 00 00 00  02"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value, json::parse(R"({"a":1,"o":null,"z":2})"));
}

std::vector<std::byte> u16_sequence(std::size_t n) {
  std::vector<std::byte> b = hex("00 01 00 00");
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::byte>((n >> (8 * i)) & 0xff));
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = static_cast<unsigned>((i * 37) % 1000 + 5);
    b.push_back(static_cast<std::byte>(v & 0xff));
    b.push_back(static_cast<std::byte>(v >> 8));
  }
  return b;
}

TEST(DyntypeDecode, LongSequencesAreSummarisedUnlessFull) {
  auto t = struct_type("D", {{"depth", sequence_of(u16)}});
  const auto bytes = u16_sequence(100);
  const auto s = decode(*t, bytes);
  ASSERT_TRUE(s.ok()) << s.error;
  EXPECT_EQ(s.value["depth"], json::parse(R"({"length":100,"head":[5,42,79,116,153,190,227,264],"min":5,"max":1004})"))
      << s.value.dump();
  DecodeOptions full;
  full.full = true;
  const auto f = decode(*t, bytes, full);
  ASSERT_TRUE(f.ok());
  ASSERT_EQ(f.value["depth"].size(), 100u);
  EXPECT_EQ(f.value["depth"][99], (99 * 37) % 1000 + 5);
  DecodeOptions low;
  low.array_summary_threshold = 100;
  EXPECT_TRUE(decode(*t, bytes, low).value["depth"].is_array());
  // Non-numeric and struct elements: length and head only.
  std::vector<std::byte> ps = hex("00 01 00 00 46 00 00 00");
  for (int i = 0; i < 70; ++i) {
    for (auto b : hex("01 00 02 00")) ps.push_back(b);
  }
  const auto p = decode(*struct_type("S", {{"ps", sequence_of(point())}}), ps);
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_EQ(p.value["ps"]["length"], 70);
  EXPECT_EQ(p.value["ps"]["head"].size(), 8u);
  EXPECT_FALSE(p.value["ps"].contains("min"));
}

TEST(DyntypeDecode, ErrorsNameThePathAndOffset) {
  auto outer = struct_type("O", {{"header", h_type()}});
  auto r = decode(*outer, hex("00 01 00 00  08 07 06 05 04 03 02 01  2a 00 00 00  00 28 6b ee 61 62 63 64"));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.value.is_null());
  EXPECT_EQ(r.error, "header.frame_id: string length 4000000000 exceeds the 4 bytes left at offset 12");
  r = decode(*struct_type("S", {{"ps", sequence_of(point())}}), hex("00 01 00 00  ff ff ff 0f 01 00"));
  EXPECT_EQ(r.error, "ps: 268435455 elements of at least 3 bytes exceed the 2 bytes left at offset 4");
  r = decode(*struct_type("S", {{"d", sequence_of(u16, 4)}}), hex("00 01 00 00  05 00 00 00"));
  EXPECT_EQ(r.error, "d: sequence length 5 exceeds its bound 4 at offset 0");
  r = decode(*struct_type("S", {{"d", sequence_of(u16)}}), hex("00 01 00 00  05 00 00 00 01 00"));
  EXPECT_EQ(r.error, "d: 5 elements of 2 bytes exceed the 2 bytes left at offset 4");
  r = decode(*struct_type("S", {{"ps", sequence_of(point())}}), hex("00 01 00 00  02 00 00 00 01 00 02 00 03 00"));
  EXPECT_EQ(r.error, "ps[1].y: int8 value of 1 bytes exceeds the 0 bytes left at offset 10");
  EXPECT_EQ(decode(*h_type(), hex("00 01")).error, "<top>: payload of 2 bytes has no 4-byte encapsulation header");
  EXPECT_EQ(decode(*h_type(), hex("00 10 00 00")).error, "<top>: unsupported encapsulation identifier 0x0010");
}

TEST(DyntypeDecode, ReadUnsignedFieldWalksOnlyAsFarAsNeeded) {
  auto frame = struct_type("F", {{"camera_id", string_type(32)}, {"header", h_type()}, {"depth", sequence_of(u16)}});
  // The depth sequence is truncated: reading header.seq must not care.
  const auto bytes =
      hex("00 01 00 00  04 00 00 00 63 61 6d 00  08 07 06 05 04 03 02 01  2a 00 00 00"
          "  01 00 00 00 00 00 00 00  ff ff 00 00");
  EXPECT_EQ(read_unsigned_field(*frame, bytes, "header.seq"), 42u);
  EXPECT_EQ(read_unsigned_field(*frame, bytes, "header.stamp_ns"), 0x0102030405060708u);
  EXPECT_EQ(read_unsigned_field(*frame, bytes, "header.frame_id"), std::nullopt);  // not an integer
  EXPECT_EQ(read_unsigned_field(*frame, bytes, "header.nope"), std::nullopt);
  EXPECT_EQ(read_unsigned_field(*frame, std::span(bytes).first(20), "header.seq"), std::nullopt);
  std::string error;
  EXPECT_FALSE(FieldPath::compile(*frame, "depth", &error));
  EXPECT_EQ(error, "'depth' is a sequence, not an integer");
  const auto path = FieldPath::compile(*frame, "header.seq");
  ASSERT_TRUE(path);
  EXPECT_EQ(path->read(bytes), 42u);
  // Mutable: found by id wherever it is, absent when not sent.
  const auto m = hex("00 0b 00 00  10 00 00 00  03 00 00 10 07 00 00 00  01 00 00 20 63 00 00 00");
  EXPECT_EQ(read_unsigned_field(*mutable_type(), m, "a"), 99u);
  EXPECT_EQ(read_unsigned_field(*mutable_type(), m, "c"), 7u);
  auto with_o = hex("00 0b 00 00  08 00 00 00  04 00 00 20 fe ff ff ff");
  EXPECT_EQ(read_unsigned_field(*mutable_type(), with_o, "o"), std::nullopt);  // negative
  EXPECT_EQ(read_unsigned_field(*mutable_type(), with_o, "a"), std::nullopt);  // not sent
}

TEST(DyntypeInstanceKey, SamplesOfOneInstanceShareAKeyWhateverTheirEncoding) {
  const auto header = struct_type("lab::Header", {{"seq", primitive(Kind::UInt32)}});
  const auto id = struct_type("lab::Id", {{"cell", primitive(Kind::UInt16), true}, {"note", string_type()}});
  const auto pose = struct_type(
      "lab::Pose",
      {{"header", header}, {"object", string_type(32), true}, {"id", id, true}, {"x", primitive(Kind::Float64)}});
  const auto key = InstanceKey::compile(pose);
  ASSERT_TRUE(key);
  const auto sample = [&](const char* object, int cell, double x, Encoding e) {
    const json v = {{"header", {{"seq", 9}}}, {"object", object}, {"id", {{"cell", cell}, {"note", "n"}}}, {"x", x}};
    return encode(*pose, v, e).bytes;
  };
  const auto a = key->read(sample("peg", 2, 0.5, Encoding::Xcdr1));
  ASSERT_TRUE(a);
  EXPECT_EQ(*a, R"({"object":"peg","id":{"cell":2}})") << "only the key members; the nested struct by its own key";
  EXPECT_EQ(key->read(sample("peg", 2, 7.0, Encoding::Xcdr2)), a);
  EXPECT_NE(key->read(sample("peg", 3, 0.5, Encoding::Xcdr1)), a);
  EXPECT_NE(key->read(sample("block", 2, 0.5, Encoding::Xcdr1)), a);
  // A dispose carries the key members alone.
  const auto key_only =
      encode(
          *struct_type("lab::Pose", {{"object", string_type(32), true},
                                     {"id", struct_type("lab::Id", {{"cell", primitive(Kind::UInt16), true}}), true}}),
          json{{"object", "peg"}, {"id", {{"cell", 2}}}}, Encoding::Xcdr1)
          .bytes;
  EXPECT_EQ(key->read(key_only, true), a);
  const auto truncated = sample("peg", 2, 0.5, Encoding::Xcdr1);
  EXPECT_EQ(key->read(std::span(truncated).first(6)), std::nullopt);
  EXPECT_FALSE(InstanceKey::compile(header)) << "no key member";
}

TEST(DyntypeDecode, DefaultValues) {
  EXPECT_EQ(default_value(*h_type()), json({{"stamp_ns", 0}, {"seq", 0}, {"frame_id", ""}}));
  auto big = array_of(u16, {1000});
  EXPECT_EQ(default_value(*big)["length"], 1000);
  DecodeOptions full;
  full.full = true;
  EXPECT_EQ(default_value(*big, full).size(), 1000u);
}

}  // namespace
}  // namespace mitori::dyn
