#include <gtest/gtest.h>

#include "mitori/dyntype/idl.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace mitori::dyn {
namespace {

const TypeRef f64 = primitive(Kind::Float64);
const TypeRef u32 = primitive(Kind::UInt32);
const TypeRef u64 = primitive(Kind::UInt64);
const TypeRef i64 = primitive(Kind::Int64);

Member key(std::string name, TypeRef t) { return Member{std::move(name), std::move(t), true}; }

TypeRef header() {
  return struct_type("mitori::common::Header", {{"stamp_ns", i64}, {"seq", u64}, {"frame_id", string_type(32)}});
}
TypeRef stamp() { return struct_type("mitori::common::Stamp", {{"stamp_ns", i64}, {"seq", u64}}); }
TypeRef vec3() { return struct_type("mitori::common::Vec3", {{"x", f64}, {"y", f64}, {"z", f64}}); }
TypeRef pose() {
  auto q = struct_type("mitori::common::Quaternion", {{"w", f64}, {"x", f64}, {"y", f64}, {"z", f64}});
  return struct_type("mitori::common::Pose", {{"position_m", vec3()}, {"orientation", q}});
}

TypeRef arm_setpoint() {
  auto mode =
      enum_type("mitori::control::ArmMode", {{"ARM_HOLD", 0}, {"ARM_JOINT_POSITION", 1}, {"ARM_CARTESIAN_POSE", 2}});
  return struct_type("mitori::control::ArmSetpoint", {key("arm_id", u32),
                                                      {"stamp", stamp()},
                                                      {"mode", mode},
                                                      {"joint_position_rad", array_of(f64, {7})},
                                                      {"base_T_tcp", pose()},
                                                      {"valid_until_ns", i64}});
}

TypeRef depth_frame() {
  auto intr = struct_type("mitori::sensing::PinholeIntrinsics", {{"fx", f64}, {"fy", f64}, {"cx", f64}, {"cy", f64}});
  const TypeRef f32 = primitive(Kind::Float32);
  return struct_type("mitori::sensing::DepthFrame", {key("camera_id", string_type(32)),
                                                     {"header", header()},
                                                     {"width", u32},
                                                     {"height", u32},
                                                     {"intrinsics", intr},
                                                     {"depth_unit_m", f32},
                                                     {"min_valid_m", f32},
                                                     {"max_valid_m", f32},
                                                     {"depth", sequence_of(primitive(Kind::UInt16), 1228800)}});
}

TypeRef contact_state() {
  auto ctype = enum_type("mitori::task::ContactType",
                         {{"CONTACT_VERTEX_FACE", 0}, {"CONTACT_FACE_VERTEX", 1}, {"CONTACT_EDGE_EDGE", 2}});
  auto element = struct_type("mitori::task::ContactElement", {{"type", ctype},
                                                              {"grasped_feature_id", u32},
                                                              {"environment_feature_id", u32},
                                                              {"point_m", vec3()},
                                                              {"normal", vec3()},
                                                              {"edge_grasped", vec3()},
                                                              {"edge_environment", vec3()}});
  const TypeRef u8 = primitive(Kind::UInt8);
  auto dofs = struct_type("mitori::task::DofCounts", {{"maintaining", u8}, {"detaching", u8}, {"constraining", u8}});
  auto analysis = struct_type("mitori::task::ContactAnalysis", {{"elements", sequence_of(element, 64)},
                                                                {"translation", dofs},
                                                                {"rotation", dofs},
                                                                {"motion", dofs},
                                                                {"singular", primitive(Kind::Bool)}});
  return struct_type("mitori::task::ContactState", {key("grasped_object_id", string_type(32)),
                                                    key("environment_object_id", string_type(32)),
                                                    {"header", header()},
                                                    {"state_index", u32},
                                                    {"analysis", analysis}});
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The project's IDL, concatenated in dependency order: what a self-contained schema holds.
std::string project_idl() {
  const auto dir = std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "idl";
  std::string all;
  for (const char* f : {"common.idl", "sensing.idl", "perception.idl", "task.idl", "skill.idl", "control.idl",
                        "system.idl", "bench.idl"}) {
    all += read(dir / f);
  }
  return all;
}

TEST(DyntypeIdl, ParsesTheProjectIdl) {
  const std::string idl = project_idl();
  ASSERT_FALSE(idl.empty());
  EXPECT_TRUE(equal(*parse_omgidl(idl, "mitori::common::Header"), *header()));
  EXPECT_TRUE(equal(*parse_omgidl(idl, "mitori::control::ArmSetpoint"), *arm_setpoint()));
  EXPECT_TRUE(equal(*parse_omgidl(idl, "mitori::sensing::DepthFrame"), *depth_frame()));
  EXPECT_TRUE(equal(*parse_omgidl(idl, "::mitori::task::ContactState"), *contact_state()));
  // Every topic type parses and survives the writer.
  for (const char* name : {"mitori::sensing::DepthFrame", "mitori::perception::ObjectPose",
                           "mitori::task::ContactState", "mitori::task::TaskModel", "mitori::skill::SubSkillCommand",
                           "mitori::skill::SubSkillStatus", "mitori::control::ArmSetpoint", "mitori::control::ArmState",
                           "mitori::control::HandSetpoint", "mitori::control::HandState", "mitori::system::Health",
                           "mitori::system::StreamStats", "mitori::bench::Payload"}) {
    SCOPED_TRACE(name);
    const TypeRef t = parse_omgidl(idl, name);
    ASSERT_EQ(t->kind, Kind::Struct);
    EXPECT_TRUE(equal(*parse_omgidl(to_omgidl(*t), name), *t)) << to_omgidl(*t);
  }
  const TypeRef hand = parse_omgidl(idl, "mitori::control::HandState");
  EXPECT_EQ(hand->members[4].type->dims, std::vector<std::uint32_t>{5});
  EXPECT_EQ(hand->members[4].type->element->members[0].type->dims, std::vector<std::uint32_t>{3});
  // An unscoped name is accepted when it is unique.
  EXPECT_EQ(parse_omgidl(idl, "DepthFrame")->name, "mitori::sensing::DepthFrame");
}

TEST(DyntypeIdl, WriterOutputForANestedType) {
  auto mode = enum_type("a::b::Mode", {{"OFF", 0}, {"ON", 5}}, 8);
  auto inner = struct_type("a::Inner", {{"v", array_of(f64, {3, 2})}}, Extensibility::Appendable);
  Member opt{"note", string_type(16), false, true};
  Member k = key("id", u32);
  k.id = 7;
  opt.id = 8;
  Member in{"inner", inner};
  in.id = 9;
  Member m{"mode", mode};
  m.id = 10;
  Member rows{"rows", sequence_of(array_of(primitive(Kind::Int16), {4}), 10)};
  rows.id = 11;
  auto top = struct_type("a::b::Top", {k, opt, in, m, rows}, Extensibility::Mutable);
  const std::string expected =
      "module a {\n"
      "  @appendable\n"
      "  struct Inner {\n"
      "    double v[3][2];\n"
      "  };\n"
      "  module b {\n"
      "    @bit_bound(8)\n"
      "    enum Mode {\n"
      "      OFF,\n"
      "      @value(5) ON\n"
      "    };\n"
      "    typedef int16 Top_rows_array[4];\n"
      "    @mutable\n"
      "    struct Top {\n"
      "      @key @id(7) uint32 id;\n"
      "      @optional @id(8) string<16> note;\n"
      "      @id(9) a::Inner inner;\n"
      "      @id(10) a::b::Mode mode;\n"
      "      @id(11) sequence<a::b::Top_rows_array, 10> rows;\n"
      "    };\n"
      "  };\n"
      "};\n";
  EXPECT_EQ(to_omgidl(*top), expected);
  EXPECT_TRUE(equal(*parse_omgidl(expected, "a::b::Top"), *top));
}

TEST(DyntypeIdl, WriterDefinesSharedTypesOnce) {
  const std::string idl = to_omgidl(*contact_state());
  std::size_t count = 0;
  for (auto p = idl.find("struct Vec3"); p != std::string::npos; p = idl.find("struct Vec3", p + 1)) ++count;
  EXPECT_EQ(count, 1u);
  EXPECT_LT(idl.find("struct Vec3"), idl.find("struct ContactElement"));
  EXPECT_EQ(idl.find('#'), std::string::npos);
  EXPECT_THROW(to_omgidl(*string_type()), std::invalid_argument);
  // Two different types under one name cannot share a schema.
  auto a = struct_type("x::A", {{"v", u32}});
  auto a2 = struct_type("x::A", {{"w", u32}});
  EXPECT_THROW(to_omgidl(*struct_type("x::T", {{"p", a}, {"q", a2}})), std::invalid_argument);
}

TEST(DyntypeIdl, ParsesTheSubsetRealFilesUse) {
  const char* idl = R"(
    #include "other.idl"
    #pragma keylist Foo id
    /* block
       comment */
    module m {
      const uint32 N = 7;
      const long M = (N + 1) * 2;   // 16
      const double PI = 3.14;
      const string NAME = "x";
      typedef double Row[N];
      typedef sequence<long, M> Longs;
      @extensibility(APPENDABLE) enum Color { RED, @value(10) GREEN, BLUE, };
      module inner {
        @topic @mutable
        struct Foo {
          @key unsigned long long id;
          @id(5) short s; unsigned short us;
          long l; unsigned long ul; long long ll;
          @optional @default(3) float f;
          Row rows[2];
          Longs longs;
          sequence<sequence<char, 4>> nested;
          m::Color color;
          boolean b; octet o; int8 i8; uint8 u8; string<M> str;
          @key(FALSE) @unit("m") @range(min=0, max=1) double d, e[N];
        };
      };
    };
  )";
  const TypeRef t = parse_omgidl(idl, "m::inner::Foo");
  ASSERT_EQ(t->members.size(), 18u);
  EXPECT_EQ(t->extensibility, Extensibility::Mutable);
  EXPECT_TRUE(t->members[0].key);
  EXPECT_EQ(t->members[0].type->kind, Kind::UInt64);
  EXPECT_EQ(t->members[1].id, 5u);
  EXPECT_EQ(t->members[2].id, 6u);
  EXPECT_EQ(t->members[1].type->kind, Kind::Int16);
  EXPECT_EQ(t->members[2].type->kind, Kind::UInt16);
  EXPECT_EQ(t->members[3].type->kind, Kind::Int32);
  EXPECT_EQ(t->members[4].type->kind, Kind::UInt32);
  EXPECT_EQ(t->members[5].type->kind, Kind::Int64);
  EXPECT_TRUE(t->members[6].optional);
  EXPECT_EQ(t->members[7].type->dims, std::vector<std::uint32_t>{2});
  EXPECT_EQ(t->members[7].type->element->dims, std::vector<std::uint32_t>{7});
  EXPECT_EQ(t->members[8].type->bound, 16u);
  EXPECT_EQ(t->members[9].type->element->bound, 4u);
  const Type& color = *t->members[10].type;
  EXPECT_EQ(color.name, "m::Color");
  EXPECT_EQ(color.extensibility, Extensibility::Appendable);
  ASSERT_EQ(color.enumerators.size(), 3u);
  EXPECT_EQ(color.enumerators[1].value, 10);
  EXPECT_EQ(color.enumerators[2].value, 11);
  EXPECT_EQ(t->members[15].type->bound, 16u);
  EXPECT_FALSE(t->members[16].key);
  EXPECT_EQ(t->members[17].type->dims, std::vector<std::uint32_t>{7});
  EXPECT_TRUE(equal(*parse_omgidl(to_omgidl(*t), "m::inner::Foo"), *t)) << to_omgidl(*t);
}

void expect_error(const char* idl, const char* top, const std::string& fragment, std::size_t line) {
  try {
    parse_omgidl(idl, top);
    ADD_FAILURE() << "no error for: " << idl;
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
  }
}

TEST(DyntypeIdl, ErrorsSayWhereAndWhat) {
  expect_error("module m {\n  union U switch (long) { case 1: long a; };\n};", "m::U", "'union' is not supported", 2);
  expect_error("struct S {\n  map<long, long> m;\n};", "S", "'map' is not supported", 2);
  expect_error("struct S { wstring w; };", "S", "'wstring' is not supported", 1);
  expect_error("struct S { long double d; };", "S", "'long double' is not supported", 1);
  expect_error("struct S {\n  long a\n};", "S", "expected ';', got '}'", 3);
  expect_error("struct S { Missing m; };", "S", "unknown type 'Missing'", 1);
  expect_error("struct S { long a[N]; };", "S", "unknown constant 'N'", 1);
  expect_error("const long N = 0;\nstruct S { long a[N]; };", "S", "must be 1 ..", 2);
  expect_error("struct S { long a; };", "T", "type 'T' is not defined (defined: S)", 1);
  expect_error("struct S { long a; long a; };", "S", "declared twice", 1);
  expect_error("struct S { long a; }; /* open", "S", "unterminated", 1);
  expect_error("struct S : B { long a; };", "S", "inheritance", 1);
  try {
    parse_omgidl("struct S {\n  long a\n};", "S");
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "3:1: expected ';', got '}'");
    EXPECT_EQ(e.column(), 1u);
  }
}

TEST(DyntypeIdl, ScopedNamesResolveFromTheInnermostModule) {
  const char* idl = R"(
    module a { struct T { long x; }; module b { struct T { short y; }; struct U { T t; a::T at; b::T bt; }; }; };
  )";
  const TypeRef u = parse_omgidl(idl, "a::b::U");
  EXPECT_EQ(u->members[0].type->name, "a::b::T");
  EXPECT_EQ(u->members[1].type->name, "a::T");
  EXPECT_EQ(u->members[2].type->name, "a::b::T");
  // Ambiguous short names are refused.
  EXPECT_THROW(parse_omgidl(idl, "T"), ParseError);
}

}  // namespace
}  // namespace mitori::dyn
