#include <gtest/gtest.h>

#include "mitori/dyntype/select.hpp"
#include "mitori/dyntype/type.hpp"

namespace mitori::dyn {
namespace {

TEST(DyntypeModel, PrimitivesAreSharedAndSized) {
  EXPECT_EQ(primitive(Kind::Int32), primitive(Kind::Int32));
  EXPECT_EQ(wire_size(*primitive(Kind::Bool)), 1u);
  EXPECT_EQ(wire_size(*primitive(Kind::UInt16)), 2u);
  EXPECT_EQ(wire_size(*primitive(Kind::Float32)), 4u);
  EXPECT_EQ(wire_size(*primitive(Kind::Float64)), 8u);
  EXPECT_EQ(wire_size(*string_type()), 0u);
  EXPECT_THROW(primitive(Kind::String), std::invalid_argument);
  EXPECT_EQ(wire_size(*enum_type("E", {{"A", 0}}, 8)), 1u);
  EXPECT_EQ(wire_size(*enum_type("E", {{"A", 0}}, 16)), 2u);
  EXPECT_EQ(wire_size(*enum_type("E", {{"A", 0}})), 4u);
  EXPECT_TRUE(is_plain(*enum_type("E", {{"A", 0}})));
  EXPECT_FALSE(is_plain(*string_type()));
}

TEST(DyntypeModel, StructTypeNumbersMembersUnlessGiven) {
  auto s = struct_type("S", {{"a", primitive(Kind::Int8)}, {"b", primitive(Kind::Int8)}});
  EXPECT_EQ(s->members[0].id, 0u);
  EXPECT_EQ(s->members[1].id, 1u);
  Member a{"a", primitive(Kind::Int8)};
  a.id = 10;
  Member b{"b", primitive(Kind::Int8)};
  b.id = 20;
  auto t = struct_type("T", {a, b}, Extensibility::Mutable);
  EXPECT_EQ(t->members[0].id, 10u);
  EXPECT_EQ(t->members[1].id, 20u);
}

TEST(DyntypeModel, EqualIsStructural) {
  auto make = [](std::uint32_t bound, Extensibility ext) {
    auto inner = struct_type("m::I", {{"x", array_of(primitive(Kind::Float64), {3})}});
    return struct_type("m::S", {{"i", inner}, {"s", sequence_of(string_type(bound), 4)}}, ext);
  };
  EXPECT_TRUE(equal(*make(8, Extensibility::Final), *make(8, Extensibility::Final)));
  EXPECT_FALSE(equal(*make(8, Extensibility::Final), *make(9, Extensibility::Final)));
  EXPECT_FALSE(equal(*make(8, Extensibility::Final), *make(8, Extensibility::Appendable)));
  EXPECT_FALSE(equal(*array_of(primitive(Kind::Int8), {2, 3}), *array_of(array_of(primitive(Kind::Int8), {3}), {2})));
  // Ids matter on the wire of mutable structs only.
  Member a{"a", primitive(Kind::Int8)};
  a.id = 5;
  auto f1 = std::make_shared<Type>(*struct_type("F", {{"a", primitive(Kind::Int8)}}));
  auto f2 = std::make_shared<Type>(*struct_type("F", {a}));
  EXPECT_TRUE(equal(*f1, *f2));
  f1->extensibility = f2->extensibility = Extensibility::Mutable;
  EXPECT_FALSE(equal(*f1, *f2));
}

TEST(DyntypeSelect, DottedAndBracketedPaths) {
  const auto v = nlohmann::ordered_json::parse(R"({"a": {"b": [10, {"c": 3}], "n": null},
      "s": {"length": 100, "head": [1, 2, 3]}})");
  EXPECT_EQ(select_field(v, "a.b.0"), 10);
  EXPECT_EQ(select_field(v, "a.b[1].c"), 3);
  EXPECT_EQ(select_field(v, "a.b.1.c"), 3);
  EXPECT_EQ(select_field(v, "s[2]"), 3);
  EXPECT_EQ(select_field(v, "s.length"), 100);
  EXPECT_TRUE(select_field(v, "s.50").is_null());
  EXPECT_TRUE(select_field(v, "a.x").is_null());
  EXPECT_TRUE(select_field(v, "a.b.2").is_null());
  EXPECT_TRUE(select_field(v, "a..b").is_null());
  EXPECT_TRUE(select_field(v, "a.").is_null());
  EXPECT_TRUE(select_field(v, "a.b[x]").is_null());
  EXPECT_TRUE(select_field(v, "a.b[1").is_null());
  EXPECT_NE(find_field(v, "a.n"), nullptr);  // present, and null
  EXPECT_EQ(find_field(v, "a.m"), nullptr);
  EXPECT_EQ(*find_field(v, ""), v);
}

TEST(DyntypeSelect, AFieldPathIsCheckedAgainstTheTypeAndAMistakeNamesWhatExists) {
  const TypeRef header = struct_type("H", {{"stamp_ns", primitive(Kind::Int64)}, {"frame_id", string_type(32)}});
  const TypeRef t = struct_type("T", {{"header", header},
                                      {"fingers", array_of(array_of(primitive(Kind::Float64), {3}), {5})},
                                      {"grid", array_of(primitive(Kind::UInt8), {2, 4})},
                                      {"points", sequence_of(header, 8)}});
  for (const char* good :
       {"header", "header.frame_id", "fingers[4][2]", "fingers.4.2", "grid[1][3]", "points[7].stamp_ns"})
    EXPECT_EQ(field_problem(*t, good), "") << good;
  EXPECT_EQ(field_problem(*t, "header.frameid"),
            "'T.header' has no member 'frameid' (its members: stamp_ns, frame_id)");
  EXPECT_EQ(field_problem(*t, "fingers[5]"), "'T.fingers' has 5 elements: no index 5");
  EXPECT_EQ(field_problem(*t, "grid[1][4]"), "'T.grid[1]' has 4 elements: no index 4");
  EXPECT_EQ(field_problem(*t, "points[8]"), "'T.points' holds at most 8 elements: no index 8");
  EXPECT_EQ(field_problem(*t, "points.x"), "'T.points' is a list: 'x' is not an index");
  EXPECT_EQ(field_problem(*t, "header.stamp_ns.x"), "'T.header.stamp_ns' has no members: 'x' goes past it");
  EXPECT_EQ(field_problem(*t, "a..b"), "'a..b' is not a field path (a.b, a.3.b, a[3].b)");
}

}  // namespace
}  // namespace mitori::dyn
