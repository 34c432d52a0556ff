// The part-pair generator (libs/parts) and its catalogue: every pair loads, volumes are the
// analytic ones, the peg fits its hole with exactly the stated clearance, the symmetry counts
// are the hand-counted ones, bad specs are named, OFF text round-trips, and the committed
// models/ files are what the generator writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <unistd.h>

#include "mitori/contact/solid.hpp"
#include "mitori/parts/catalogue.hpp"
#include "mitori/parts/maker.hpp"
#include "mitori/parts/off.hpp"
#include "mitori/parts/random_pair.hpp"
#include "mitori/parts/section.hpp"
#include "parts_cli.hpp"

namespace {

using namespace mitori;
using parts::PairSpec;
constexpr double kMm = 0.001;
constexpr double kMm3 = kMm * kMm * kMm;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// The message of what `f` throws as std::invalid_argument ("" when it does not throw).
template <typename F>
std::string thrown(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

double hole_depth(const parts::HoleSpec& h, const parts::BlockSpec& b) { return h.through ? b.size_m.z() : h.depth_m; }

// The hole's volume from its sections: a prism of the wall's section below the chamfer, and the
// chamfer's frustum by the prismatoid rule (exact: a mitred offset's area is quadratic in the
// offset, so the area of a section through the frustum is quadratic in its height).
double hole_volume(const parts::HoleSpec& h, const parts::BlockSpec& b) {
  const double a_wall = parts::area(parts::offset(h.section, h.clearance_m));
  double v = a_wall * (hole_depth(h, b) - h.chamfer_m);
  if (h.chamfer_m > 0) {
    const double a_mid = parts::area(parts::offset(h.section, h.clearance_m + h.chamfer_m / 2));
    const double a_mouth = parts::area(parts::offset(h.section, h.clearance_m + h.chamfer_m));
    v += h.chamfer_m / 6 * (a_wall + 4 * a_mid + a_mouth);
  }
  return v;
}

TEST(PartsSection, MakersAreCentredOnTheAreaCentroidWithTheHandComputedAreas) {
  const double r3 = std::sqrt(3.0);
  const struct {
    parts::Section s;
    double area_mm2;
  } cases[] = {
      {parts::rectangle(36 * kMm, 22 * kMm), 36.0 * 22},
      {parts::regular_polygon(6, 28 * kMm), 28.0 * 28 * r3 / 2},  // six triangles of height 14 mm
      {parts::regular_polygon(3, 30 * kMm / r3), 30.0 * 30 * r3 / 4},
      {parts::l_section(32 * kMm, 32 * kMm, 14 * kMm), 32.0 * 14 + 18.0 * 14},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.s.label);
    EXPECT_NO_THROW(parts::check_section(c.s));
    EXPECT_NEAR(parts::area(c.s) / (kMm * kMm), c.area_mm2, 1e-9);
    EXPECT_LT(parts::centroid(c.s).norm(), 1e-15);
  }
  // One flat facing -y: the first edge lies at y = -across_flats / 2.
  const auto hex = parts::regular_polygon(6, 28 * kMm);
  EXPECT_NEAR(hex.points[0].y(), -14 * kMm, 1e-15);
  EXPECT_NEAR(hex.points[1].y(), -14 * kMm, 1e-15);
  EXPECT_FALSE(parts::is_convex(parts::l_section(32 * kMm, 32 * kMm, 14 * kMm)));
}

TEST(PartsSection, OffsetMovesEveryEdgeOutwardByTheDistance) {
  const auto l = parts::l_section(32 * kMm, 20 * kMm, 8 * kMm);
  const auto grown = parts::offset(l, 0.5 * kMm);
  ASSERT_EQ(grown.points.size(), l.points.size());
  const size_t n = l.points.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = (l.points[(i + 1) % n] - l.points[i]).normalized();
    const Eigen::Vector2d out(e.y(), -e.x());
    // Both ends of the grown edge lie on the edge's line moved out by 0.5 mm.
    EXPECT_NEAR(out.dot(grown.points[i] - l.points[i]), 0.5 * kMm, 1e-12) << "edge " << i;
    EXPECT_NEAR(out.dot(grown.points[(i + 1) % n] - l.points[i]), 0.5 * kMm, 1e-12) << "edge " << i;
  }
  // A rectangle grown by d is the rectangle 2d larger each way.
  EXPECT_NEAR(parts::area(parts::offset(parts::rectangle(0.03, 0.02), 0.001)), 0.032 * 0.022, 1e-15);
}

TEST(PartsSection, BadPolygonsAndOffsetsThrow) {
  using V = Eigen::Vector2d;
  EXPECT_NE(thrown([] { parts::check_section({{V(0, 0), V(1, 0)}, ""}); }).find("at least 3"), std::string::npos);
  EXPECT_NE(thrown([] {
              parts::check_section({{V(0, 0), V(0, 1), V(1, 1), V(1, 0)}, ""});
            }).find("clockwise"),
            std::string::npos);
  EXPECT_NE(thrown([] {
              parts::check_section({{V(0, 0), V(1, 1), V(1, 0), V(0, 1)}, ""});
            }).find("cross"),
            std::string::npos);
  EXPECT_NE(thrown([] {
              parts::check_section({{V(0, 0), V(1, 0), V(1, 0), V(0, 1)}, ""});
            }).find("zero length"),
            std::string::npos);
  EXPECT_EQ(thrown([] {
              parts::check_section({{V(0, 0), V(0, 1), V(1, 1)}, ""}, "hole.section");
            }).rfind("hole.section: ", 0),
            0u);
  EXPECT_EQ(thrown([] { parts::check_section({{V(0, 0), V(1, 0), V(1, 1), V(0, 1)}, ""}); }), "");
  // Inward by more than half the thinner leg, an edge turns round.
  EXPECT_NE(thrown([] { parts::offset(parts::l_section(0.03, 0.03, 0.01), -0.006); }).find("vanishes"),
            std::string::npos);
  EXPECT_NE(thrown([] { parts::rectangle(0, 0.01); }).find("width_x"), std::string::npos);
  EXPECT_NE(thrown([] { parts::l_section(0.02, 0.02, 0.02); }).find("thickness"), std::string::npos);
}

TEST(PartsCatalogue, HasTheListedPairsWithinTheCameraAndWithAPutDownStrip) {
  std::vector<std::string> names;
  for (const auto& p : parts::catalogue()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"square_peg", "rect_peg", "hex_peg", "tri_peg", "l_peg", "through_hole",
                                             "offset_turned_hole", "chamfered_hole"}));
  for (const auto& p : parts::catalogue()) {
    SCOPED_TRACE(p.name);
    EXPECT_LE(p.block.size_m.maxCoeff(), 0.120 + 1e-12);
    EXPECT_GE(parts::put_down_strip_m(p.block), parts::peg_width_m(p.section) + 0.005 - 1e-12);
    EXPECT_EQ(p.block.hole.section.points, p.section.points);
  }
}

// Held-out parts: every seed gives a valid pair within the same promises as the catalogue's,
// the same pair each time, and the draws cover every kind of section and hole.
TEST(PartsRandom, EverySeedGivesAValidPairWithinTheCataloguesPromises) {
  std::set<size_t> corners;
  int through = 0, chamfered = 0, turned = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    SCOPED_TRACE(seed);
    const PairSpec p = parts::random_pair(seed);
    EXPECT_EQ(p.name, "random-" + std::to_string(seed));
    EXPECT_LE(p.block.size_m.maxCoeff(), 0.120 + 1e-12);
    EXPECT_GE(parts::put_down_strip_m(p.block), parts::peg_width_m(p.section) + 0.005 - 1e-12);
    EXPECT_GE(p.block.hole.clearance_m, 0.05e-3 - 1e-12);
    EXPECT_LE(p.block.hole.clearance_m, 0.5e-3 + 1e-12);
    const auto peg = parts::make_peg(p);
    const auto block = parts::make_block(p);
    EXPECT_GT(peg.volume(), 0);
    EXPECT_GT(block.volume(), 0);
    EXPECT_EQ(parts::random_pair(seed).block.hole.centre_m, p.block.hole.centre_m);
    corners.insert(p.section.points.size());
    through += p.block.hole.through;
    chamfered += p.block.hole.chamfer_m > 0;
    turned += p.block.hole.yaw_rad != 0;
  }
  EXPECT_GE(corners.size(), 5u);  // triangles to octagons, rectangles, Ls
  EXPECT_GT(through, 0);
  EXPECT_GT(chamfered, 0);
  EXPECT_GT(turned, 0);
}

TEST(PartsCatalogue, TheThesisPairIsTheShippedOneVertexForVertexAndFaceForFace) {
  // The hand-written models/square_peg files before the generator, as tests and benchmarks index
  // their features (face 5, vertex 8, ...).
  const auto peg = contact::Polyhedron::parse_off(R"(OFF
8 6 12
-0.015 -0.015 0.000
 0.015 -0.015 0.000
 0.015  0.015 0.000
-0.015  0.015 0.000
-0.015 -0.015 0.080
 0.015 -0.015 0.080
 0.015  0.015 0.080
-0.015  0.015 0.080
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 1 2 6 5
4 2 3 7 6
4 3 0 4 7
)",
                                                  "thesis peg");
  const auto block = contact::Polyhedron::parse_off(R"(OFF
16 14 0
-0.050 -0.050 0.000
 0.050 -0.050 0.000
 0.050  0.050 0.000
-0.050  0.050 0.000
-0.050 -0.050 0.060
 0.050 -0.050 0.060
 0.050  0.050 0.060
-0.050  0.050 0.060
-0.015 -0.015 0.060
 0.015 -0.015 0.060
 0.015  0.015 0.060
-0.015  0.015 0.060
-0.015 -0.015 0.020
 0.015 -0.015 0.020
 0.015  0.015 0.020
-0.015  0.015 0.020
4 0 3 2 1
4 0 1 5 4
4 1 2 6 5
4 2 3 7 6
4 3 0 4 7
4 4 5 9 8
4 5 6 10 9
4 6 7 11 10
4 7 4 8 11
4 8 9 13 12
4 9 10 14 13
4 10 11 15 14
4 11 8 12 15
4 12 13 14 15
)",
                                                    "thesis block");
  const auto& pair = parts::catalogue_pair("square_peg");
  for (const auto& [made, shipped] :
       {std::pair{parts::make_peg(pair), peg}, std::pair{parts::make_block(pair), block}}) {
    SCOPED_TRACE(made.name);
    ASSERT_EQ(made.vertices.size(), shipped.vertices.size());
    for (size_t i = 0; i < made.vertices.size(); ++i)
      EXPECT_LT((made.vertices[i] - shipped.vertices[i]).norm(), 1e-15) << "vertex " << i;
    ASSERT_EQ(made.faces.size(), shipped.faces.size());
    for (size_t i = 0; i < made.faces.size(); ++i) EXPECT_EQ(made.faces[i].vertices, shipped.faces[i].vertices);
    EXPECT_NEAR(made.volume(), shipped.volume(), 1e-15);
  }
}

TEST(PartsCatalogue, EveryPairLoadsAndHasTheAnalyticVolumes) {
  for (const auto& p : parts::catalogue()) {
    SCOPED_TRACE(p.name);
    const auto files = parts::pair_files(p);
    const auto peg = contact::Polyhedron::parse_off(files.peg_off, p.name + "/peg.off");
    const auto block = contact::Polyhedron::parse_off(files.block_off, p.name + "/block.off");
    const double peg_mm3 = parts::area(p.section) * p.peg_length_m / kMm3;
    const double block_mm3 = (p.block.size_m.prod() - hole_volume(p.block.hole, p.block)) / kMm3;
    EXPECT_NEAR(parts::make_peg(p).volume() / kMm3, peg_mm3, 1e-6);
    EXPECT_NEAR(parts::make_block(p).volume() / kMm3, block_mm3, 1e-6);
    // The files' coordinates are rounded to the nanometre: a part in 10^7 of a 14 mm radius.
    EXPECT_NEAR(peg.volume() / kMm3, peg_mm3, 1e-6 * peg_mm3);
    EXPECT_NEAR(block.volume() / kMm3, block_mm3, 1e-6 * block_mm3);
    // The comments say what made the file.
    EXPECT_NE(files.block_off.find("generated by mitori-parts catalogue; do not edit by hand"), std::string::npos);
  }
  // By hand: 100 x 100 x 60 less the wall prism (31 mm square, 38 mm) and a square frustum from
  // 31 to 35 mm, 2 mm high: h/3 (A1 + A2 + sqrt(A1 A2)).
  const auto block = parts::make_block(parts::catalogue_pair("chamfered_hole"));
  EXPECT_NEAR(block.volume() / kMm3, 100.0 * 100 * 60 - 31.0 * 31 * 38 - 2.0 / 3 * (31 * 31 + 35 * 35 + 31 * 35), 1e-6);
  EXPECT_NEAR(parts::make_block(parts::catalogue_pair("square_peg")).volume() / kMm3, 564000, 1e-6);
}

TEST(PartsCatalogue, ThePegFitsItsHoleWithExactlyTheStatedClearance) {
  for (const auto& p : parts::catalogue()) {
    SCOPED_TRACE(p.name);
    const auto peg = parts::make_peg(p);
    const auto block = parts::make_block(p);
    const auto& h = p.block.hole;
    const double top = p.block.size_m.z(), depth = hole_depth(h, p.block);
    // The peg in the hole, its bottom on the hole's floor (or level with the block's bottom).
    Eigen::Isometry3d block_T_peg = Eigen::Isometry3d::Identity();
    block_T_peg.translate(Eigen::Vector3d(h.centre_m.x(), h.centre_m.y(), top - depth));
    block_T_peg.rotate(Eigen::AngleAxisd(h.yaw_rad, Eigen::Vector3d::UnitZ()));
    // Every side of the peg has a wall facing it, parallel, exactly the clearance away.
    int sides = 0;
    for (const auto& f : peg.faces) {
      if (std::abs(f.normal.z()) > 1e-9) continue;
      ++sides;
      const Eigen::Vector3d n = block_T_peg.linear() * f.normal;
      const double offset = n.dot(block_T_peg * peg.vertices[static_cast<size_t>(f.vertices[0])]);
      int walls = 0;
      for (const auto& w : block.faces)
        if ((w.normal + n).norm() < 1e-9) {
          // w.offset is -n . x on the wall: the wall lies at n . x = offset + clearance.
          if (std::abs(-w.offset - (offset + h.clearance_m)) < 1e-9) ++walls;
        }
      EXPECT_EQ(walls, 1) << "peg side with normal " << n.transpose();
    }
    EXPECT_EQ(sides, static_cast<int>(p.section.points.size()));
    // No wall is nearer the peg than the clearance: points along the peg's side edges in the
    // hole are that far from the nearest wall (and inside the cavity, not the block).
    double nearest = 1e9;
    for (size_t i = 0; i < p.section.points.size(); ++i) {
      const Eigen::Vector3d x =
          block_T_peg * Eigen::Vector3d(p.section.points[i].x(), p.section.points[i].y(), depth / 2);
      nearest = std::min(nearest, contact::closest_surface_point(block, x).distance);
      if (h.clearance_m > 0) {
        EXPECT_FALSE(contact::contains(block, x)) << "corner " << i;
      }
    }
    EXPECT_NEAR(nearest, h.clearance_m, 1e-9);
  }
}

TEST(PartsCatalogue, SymmetryCountsAreTheHandCountedOnes) {
  // Proper motions only (a mirror turns the outward side in). A prism of section S has the
  // turns about its axis that map S onto itself, and as many that also turn it end for end
  // (a half turn about a line across the axis at mid-length, which mirrors S in that line):
  // square 4 + 4, rectangle 2 + 2, hexagon 6 + 6, triangle 3 + 3. An L with equal legs has no
  // turn about its axis but the identity, and one end-for-end turn (about its mirror line, the
  // diagonal through its corners): 2; with unequal legs only the identity. A block with a blind
  // hole keeps its top up, so only turns about z that map the box and the hole: 4 for the
  // centred square hole, 1 for any hole off the centre; a centred through hole may also turn
  // end for end: 8.
  const std::map<std::string, std::pair<size_t, size_t>> expected{
      {"square_peg", {8, 4}}, {"rect_peg", {4, 1}},     {"hex_peg", {12, 1}},           {"tri_peg", {6, 1}},
      {"l_peg", {2, 1}},      {"through_hole", {8, 8}}, {"offset_turned_hole", {4, 1}}, {"chamfered_hole", {8, 1}}};
  for (const auto& p : parts::catalogue()) {
    SCOPED_TRACE(p.name);
    EXPECT_EQ(contact::symmetries(parts::make_peg(p)).size(), expected.at(p.name).first);
    EXPECT_EQ(contact::symmetries(parts::make_block(p)).size(), expected.at(p.name).second);
  }
  EXPECT_EQ(contact::symmetries(parts::prism_peg(parts::l_section(0.03, 0.02, 0.01), 0.08, "l")).size(), 1u);
  parts::BlockSpec centred;
  centred.hole.section = parts::rectangle(0.036, 0.022);
  EXPECT_EQ(contact::symmetries(parts::holed_block(centred, "rect")).size(), 2u);
}

TEST(PartsCatalogue, SplitFacesStayOneFaceToTheContactAnalysis) {
  for (const auto& p : parts::catalogue()) {
    SCOPED_TRACE(p.name);
    const auto block = parts::make_block(p);
    std::set<int> top_patches;
    for (size_t f = 0; f < block.faces.size(); ++f)
      if (block.faces[f].normal.z() > 1 - 1e-12 && std::abs(block.faces[f].offset - p.block.size_m.z()) < 1e-12)
        top_patches.insert(block.face_patch[f]);
    EXPECT_EQ(top_patches.size(), 1u);
  }
}

TEST(PartsMaker, BadSpecsThrowNamingTheField) {
  const auto square = parts::rectangle(0.03, 0.03);
  auto block_with = [&](auto change) {
    parts::BlockSpec b;
    b.hole.section = square;
    change(b);
    return thrown([&] { parts::holed_block(b, "bad"); });
  };
  EXPECT_NE(block_with([](auto& b) { b.hole.clearance_m = -0.001; }).find("hole.clearance_m"), std::string::npos);
  EXPECT_NE(block_with([](auto& b) { b.hole.depth_m = 0.059; }).find("hole.depth_m"), std::string::npos);
  EXPECT_NE(block_with([](auto& b) { b.hole.depth_m = 0; }).find("hole.depth_m"), std::string::npos);
  EXPECT_NE(block_with([](auto& b) { b.hole.chamfer_m = 0.04; }).find("hole.chamfer_m"), std::string::npos);
  EXPECT_NE(block_with([](auto& b) { b.hole.chamfer_m = -0.001; }).find("hole.chamfer_m"), std::string::npos);
  // 15 mm of the hole + 34 mm off the centre leaves 1 mm of wall, less than 2 mm.
  EXPECT_NE(block_with([](auto& b) { b.hole.centre_m = {0.034, 0}; }).find("hole.centre_m"), std::string::npos);
  EXPECT_EQ(block_with([](auto& b) { b.hole.centre_m = {0.033, 0}; }), "");
  // A chamfer takes the mouth towards the edge as well.
  EXPECT_NE(block_with([](auto& b) {
              b.hole.centre_m = {0.033, 0};
              b.hole.chamfer_m = 0.001;
            }).find("hole.centre_m"),
            std::string::npos);
  EXPECT_NE(block_with([](auto& b) { b.size_m.z() = -1; }).find("size_m.z"), std::string::npos);
  EXPECT_NE(block_with([](auto& b) {
              std::swap(b.hole.section.points[1], b.hole.section.points[3]);
            }).find("hole.section: clockwise"),
            std::string::npos);
  EXPECT_NE(block_with([](auto& b) { b.hole.section.points.clear(); }).find("hole.section"), std::string::npos);
  EXPECT_EQ(block_with([](auto& b) {
              b.hole.depth_m = 1;  // ignored for a through hole
              b.hole.through = true;
            }),
            "");
  EXPECT_NE(thrown([&] { parts::prism_peg(square, 0, "bad"); }).find("length_m"), std::string::npos);
  EXPECT_NE(thrown([&] { parts::prism_peg(parts::Section{}, 0.08, "bad"); }).find("section"), std::string::npos);
}

TEST(PartsOff, TextRoundTripsEvenForTurnedChamferedHoles) {
  parts::BlockSpec turned;
  turned.size_m = {0.11, 0.1, 0.05};
  turned.hole.section = parts::l_section(0.03, 0.025, 0.011);
  turned.hole.clearance_m = 0.00013;
  turned.hole.centre_m = {-0.011, 0.0067};
  turned.hole.yaw_rad = 0.3;
  turned.hole.chamfer_m = 0.0017;
  std::vector<contact::Polyhedron> models{parts::holed_block(turned, "turned")};
  turned.hole.through = true;
  models.push_back(parts::holed_block(turned, "turned through"));
  for (const auto& p : parts::catalogue()) {
    models.push_back(parts::make_peg(p));
    models.push_back(parts::make_block(p));
  }
  for (const auto& m : models) {
    SCOPED_TRACE(m.name);
    const std::string off = parts::to_off(m, {"a comment", "", "two\nlines"});
    EXPECT_EQ(off.rfind("OFF\n# a comment\n#\n# two\n# lines\n", 0), 0u);
    const auto back = contact::Polyhedron::parse_off(off, m.name);
    ASSERT_EQ(back.vertices.size(), m.vertices.size());
    for (size_t i = 0; i < m.vertices.size(); ++i) EXPECT_LT((back.vertices[i] - m.vertices[i]).norm(), 1e-9);
    ASSERT_EQ(back.faces.size(), m.faces.size());
    for (size_t i = 0; i < m.faces.size(); ++i) EXPECT_EQ(back.faces[i].vertices, m.faces[i].vertices);
    EXPECT_EQ(back.edges.size(), m.edges.size());
    EXPECT_NEAR(back.volume(), m.volume(), 1e-6 * m.volume());
  }
}

TEST(PartsCatalogue, TheCommittedModelsAreWhatTheGeneratorWrites) {
  for (const auto& p : parts::catalogue()) {
    const auto files = parts::pair_files(p);
    const std::filesystem::path dir = std::filesystem::path(MITORI_MODELS_ROOT) / p.name;
    EXPECT_EQ(slurp(dir / "peg.off"), files.peg_off) << (dir / "peg.off") << ": run mitori-parts catalogue";
    EXPECT_EQ(slurp(dir / "block.off"), files.block_off) << (dir / "block.off") << ": run mitori-parts catalogue";
  }
}

TEST(PartsCli, SectionsAndSizesInMillimetres) {
  EXPECT_NEAR(parts::area(parts_cli::parse_section("rect:36x22")), 36e-3 * 22e-3, 1e-15);
  EXPECT_NEAR(parts::area(parts_cli::parse_section("square:30")), 9e-4, 1e-15);
  EXPECT_NEAR(parts::extent(parts_cli::parse_section("hex:28")).y(), 0.028, 1e-15);
  EXPECT_NEAR(parts::extent(parts_cli::parse_section("tri:30")).x(), 0.030, 1e-15);
  EXPECT_EQ(parts_cli::parse_section("l:32x32x14").points.size(), 6u);
  EXPECT_EQ(parts_cli::parse_section("ngon:8:30").points.size(), 8u);
  for (const char* bad : {"rect:36", "rect:36x", "rect:36xA", "circle:30", "l:32x32x40", "ngon:2.5:30", ""})
    EXPECT_THROW(parts_cli::parse_section(bad), parts_cli::UsageError) << bad;
  EXPECT_TRUE(parts_cli::parse_size_mm("100x90x60").isApprox(Eigen::Vector3d(0.1, 0.09, 0.06)));
  EXPECT_TRUE(parts_cli::parse_point_mm("-12,8").isApprox(Eigen::Vector2d(-0.012, 0.008)));
  EXPECT_THROW(parts_cli::parse_point_mm("12"), parts_cli::UsageError);
}

TEST(PartsCli, WritesChecksAndRefusesToOverwrite) {
  const auto dir = std::filesystem::temp_directory_path() / ("mitori_parts_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto files = parts_cli::catalogue_files(dir, {"tri_peg"});
  ASSERT_EQ(files.size(), 2u);
  std::ostringstream out;
  EXPECT_EQ(parts_cli::write_files(files, false, true, out), 1);  // missing
  EXPECT_FALSE(std::filesystem::exists(files[0].path));
  EXPECT_EQ(parts_cli::write_files(files, false, false, out), 0);
  EXPECT_EQ(parts_cli::write_files(files, false, true, out), 0);
  std::ofstream(files[1].path) << "OFF\n";
  out.str("");
  EXPECT_EQ(parts_cli::write_files(files, false, true, out), 1);
  EXPECT_NE(out.str().find("differs: " + files[1].path.string()), std::string::npos);
  EXPECT_THROW(parts_cli::write_files(files, false, false, out), parts_cli::UsageError);
  EXPECT_EQ(parts_cli::write_files(files, true, false, out), 0);
  EXPECT_EQ(slurp(files[1].path), files[1].text);
  const std::string info = parts_cli::pair_info(dir / "tri_peg");
  EXPECT_NE(info.find("symmetries 6"), std::string::npos) << info;
  EXPECT_NE(info.find("blind hole 40 mm deep"), std::string::npos) << info;
  EXPECT_NE(info.find("clearance 0.2 mm, play 0.6 mm"), std::string::npos) << info;  // a triangle's: 3 clearances
  EXPECT_THROW(parts_cli::catalogue_files(dir, {"no_such_pair"}), parts_cli::UsageError);
  std::filesystem::remove_all(dir);
}

}  // namespace
