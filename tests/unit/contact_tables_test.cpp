// Every row of thesis Tables 2.1, 2.2 and 2.3, each from a contact relation derived by hand,
// plus hand-derived physical states and the invariances the analysis must have.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "mitori/contact/motion_dofs.hpp"

namespace mitori::contact {
namespace {

using V = Eigen::Vector3d;

ContactElement element(ContactType type, const V& p, const V& n) {
  ContactElement e;  // edges stay zero (aggregate {} would leave Eigen storage uninitialised)
  e.type = type;
  e.point = p;
  e.normal = n.normalized();
  return e;
}
ContactElement vf(const V& p, const V& n) { return element(ContactType::kVertexFace, p, n); }
ContactElement fv(const V& p, const V& n) { return element(ContactType::kFaceVertex, p, n); }

DofCounts dofs(int m, int d, int c) { return {m, d, c}; }

// ---- Table 2.1: translation DOFs ------------------------------------------------------------

struct TranslationRow {
  const char* name;
  std::vector<V> normals;
  DofCounts expected;
};

class Table21 : public ::testing::TestWithParam<TranslationRow> {};

TEST_P(Table21, TranslationDofs) {
  std::vector<ContactElement> contacts;
  double x = 0;
  for (const auto& n : GetParam().normals) {
    x += 0.1;
    contacts.push_back(vf(V(x, 0.02 * x, 0), n));
  }
  EXPECT_EQ(analyze_motion(contacts).translation, GetParam().expected) << GetParam().name;
}

const V ex = V::UnitX(), ey = V::UnitY(), ez = V::UnitZ();

INSTANTIATE_TEST_SUITE_P(
    EveryRow, Table21,
    ::testing::Values(TranslationRow{"rank0_3", {}, dofs(3, 0, 0)}, TranslationRow{"rank1_2", {ez, -ez}, dofs(2, 0, 1)},
                      TranslationRow{"rank1_23", {ez}, dofs(2, 1, 0)},
                      TranslationRow{"rank2_1", {ez, -ez, ex, -ex}, dofs(1, 0, 2)},
                      TranslationRow{"rank2_12", {ez, -ez, ex}, dofs(1, 1, 1)},
                      TranslationRow{"rank2_123", {ez, ex}, dofs(1, 2, 0)},
                      TranslationRow{"rank3_0", {ex, -ex, ey, -ey, ez, -ez}, dofs(0, 0, 3)},
                      TranslationRow{"rank3_01", {ex, -ex, ey, -ey, ez}, dofs(0, 1, 2)},
                      TranslationRow{"rank3_012", {ex, -ex, ey, ez}, dofs(0, 2, 1)},
                      TranslationRow{"rank3_0123", {ex, ey, ez}, dofs(0, 3, 0)},
                      // Step 3 of the face-dimension algorithm: a positive combination of three normals
                      // cancels, so all three are equalities although no two are opposite.
                      TranslationRow{"rank2_1_by_positive_combination", {ex, ey, -(ex + ey)}, dofs(1, 0, 2)}),
    [](const auto& p) { return std::string(p.param.name); });

// ---- Table 2.2: all motion DOFs -----------------------------------------------------------

// Six linearly independent contact lines (vertex-face rows [p x n, n]).
const std::vector<std::pair<V, V>> kLines = {
    {V(0, 0, 0), ex}, {V(0, 0, 0), ey}, {V(0, 0, 0), ez}, {V(0, 1, 0), ex}, {V(0, 0, 1), ey}, {V(1, 0, 0), ez},
};

struct MotionRow {
  int rank;
  int constraining;  // rank of the implicit equalities
};

class Table22 : public ::testing::TestWithParam<MotionRow> {};

// Rank r and equality rank c: lines 1..r, the first c of them also pushed from the other side
// (a face-vertex contact at the same point: the row negated), so exactly those are equalities.
TEST_P(Table22, AllMotionDofs) {
  const auto [r, c] = GetParam();
  std::vector<ContactElement> contacts;
  for (int i = 0; i < r; ++i) {
    const auto& [p, n] = kLines[static_cast<size_t>(i)];
    contacts.push_back(vf(p, n));
    if (i < c) contacts.push_back(fv(p, n));
  }
  EXPECT_EQ(analyze_motion(contacts).motion, dofs(6 - r, r - c, c)) << "rank " << r << " eq " << c;
}

std::vector<MotionRow> all_motion_rows() {
  std::vector<MotionRow> rows;
  for (int r = 0; r <= 6; ++r)
    for (int c = r; c >= 0; --c) rows.push_back({r, c});
  return rows;  // 28 rows, as Table 2.2
}

INSTANTIATE_TEST_SUITE_P(EveryRow, Table22, ::testing::ValuesIn(all_motion_rows()), [](const auto& p) {
  return "rank" + std::to_string(p.param.rank) + "_eq" + std::to_string(p.param.constraining);
});

TEST(Table22, HasAllTwentyEightRows) { EXPECT_EQ(all_motion_rows().size(), 28u); }

// ---- Table 2.3: rotation axis types --------------------------------------------------------

// The configurations, derived by hand in the comments: each names the rotations left.
std::vector<ContactElement> plates_clamp_z() {  // a cube clamped between two plates
  std::vector<ContactElement> c;
  for (double x : {-1.0, 1.0})
    for (double y : {-1.0, 1.0}) {
      c.push_back(vf(V(x, y, -1), ez));
      c.push_back(vf(V(x, y, 1), -ez));
    }
  return c;
}
std::vector<ContactElement> walls(const V& axis) {  // the cube's two faces normal to `axis` held
  std::vector<ContactElement> c;
  const V u = axis.unitOrthogonal();
  const V w = axis.cross(u);
  for (double a : {-1.0, 1.0})
    for (double b : {-1.0, 1.0}) {
      c.push_back(vf(-axis + a * u + b * w, axis));
      c.push_back(vf(axis + a * u + b * w, -axis));
    }
  return c;
}
std::vector<ContactElement> operator+(std::vector<ContactElement> a, const std::vector<ContactElement>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
// Two opposite pushes at different places: a couple that allows rotation one way only.
std::vector<ContactElement> couple(const V& p, const V& n) { return {vf(p, n), vf(-p, -n)}; }
// A thin edge along x clamped from above and below at x = -1 and x = 1.
std::vector<ContactElement> clamped_edge() {
  return {vf(V(-1, 0, 0), ez), vf(V(1, 0, 0), ez), vf(V(-1, 0, 0), -ez), vf(V(1, 0, 0), -ez)};
}

struct AxisRow {
  const char* name;
  std::vector<ContactElement> contacts;
  AxisTypes expected;
};

class Table23 : public ::testing::TestWithParam<AxisRow> {};

TEST_P(Table23, AxisTypes) {
  EXPECT_EQ(analyze_motion(GetParam().contacts).axes, GetParam().expected) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(EveryRow, Table23,
                         ::testing::Values(
                             // Rank 0: a vertex on a plane; translation makes up for any rotation.
                             AxisRow{"rank0_point_on_plane", {vf(V(0.1, 0.2, 0), ez)}, {3, 0, 0}},
                             // Rank 1 {2}: the clamped edge turns about x and z, never about y.
                             AxisRow{"rank1_clamped_edge", clamped_edge(), {2, 0, 1}},
                             // Rank 1 {2,3}: a bar pushed up at x=1 and down at x=-1 turns about y one way only.
                             AxisRow{"rank1_one_couple", couple(V(1, 0, 0), ez), {2, 1, 0}},
                             // Rank 2 {1}: a cube between two plates turns about z only.
                             AxisRow{"rank2_between_plates", plates_clamp_z(), {1, 0, 2}},
                             // Rank 2 {1,2}: the clamped edge plus an x couple: z one way only, x both, y never.
                             AxisRow{"rank2_edge_and_couple", clamped_edge() + couple(V(0, 1, 0), ex), {1, 1, 1}},
                             // Rank 2 {1,2,3}: two couples: y and x one way each, z both ways.
                             AxisRow{"rank2_two_couples", couple(V(1, 0, 0), ez) + couple(V(0, 1, 0), ez), {1, 2, 0}},
                             // Rank 3 {0}: a cube held on all six faces.
                             AxisRow{"rank3_boxed", walls(ex) + walls(ey) + walls(ez), {0, 0, 3}},
                             // Rank 3 {0,1}: between plates plus an x couple: z one way, x and y never.
                             AxisRow{"rank3_plates_and_couple", plates_clamp_z() + couple(V(0, 1, 0), ex), {0, 1, 2}},
                             // Rank 3 {0,1,2}: clamped edge plus two couples: x and z one way, y never.
                             AxisRow{"rank3_edge_and_two_couples",
                                     clamped_edge() + couple(V(0, 1, 0), ex) + couple(V(0, 0, 1), ey),
                                     {0, 2, 1}},
                             // Rank 3 {0,1,2,3}: three couples: every axis one way only.
                             AxisRow{"rank3_three_couples",
                                     couple(V(1, 0, 0), ez) + couple(V(0, 1, 0), ez) + couple(V(0, 1, 0), ex),
                                     {0, 3, 0}}),
                         [](const auto& p) { return std::string(p.param.name); });

// ---- Hand-derived physical states ------------------------------------------------------------

TEST(PhysicalStates, BlockOnATable) {
  std::vector<ContactElement> c;
  for (double x : {-0.05, 0.05})
    for (double y : {-0.03, 0.03}) c.push_back(vf(V(x, y, 0), ez));
  const auto m = analyze_motion(c);
  EXPECT_EQ(m.translation, dofs(2, 1, 0));  // slide in the plane, lift
  EXPECT_EQ(m.motion, dofs(3, 3, 0));       // slide x2 + spin about z; lift, tilt x2
  EXPECT_EQ(m.rotation, dofs(1, 2, 0));     // spin about z; tilting detaches
  EXPECT_EQ(m.axes, (AxisTypes{3, 0, 0}));
}

TEST(PhysicalStates, BlockInACorner) {
  // A block's bottom on the floor and two side faces against two walls (x and y).
  std::vector<ContactElement> c = {vf(V(0, 0, 0), ez),   vf(V(1, 0, 0), ez),   vf(V(0, 1, 0), ez),
                                   vf(V(1, 1, 0), ez),   vf(V(0, 0, 0.5), ex), vf(V(0, 1, 0.5), ex),
                                   vf(V(0, 0, 0.2), ey), vf(V(1, 0, 0.2), ey)};
  const auto m = analyze_motion(c);
  EXPECT_EQ(m.translation, dofs(0, 3, 0));  // every translation moves away from some face
  EXPECT_EQ(m.motion.maintaining, 0);
  EXPECT_EQ(m.motion.constraining, 0);
}

TEST(PhysicalStates, SquarePegInAThroughHole) {
  // Peg along z; its four side faces touch the hole's walls at two heights (z = -1 and 1).
  std::vector<ContactElement> c = walls(ex) + walls(ey);
  for (auto& e : c) e.point = V(e.point.x() * 0.01, e.point.y() * 0.01, e.point.z() * 0.01);
  const auto m = analyze_motion(c);
  EXPECT_EQ(m.translation, dofs(1, 0, 2));  // along the axis only
  EXPECT_EQ(m.motion, dofs(1, 0, 5));
  EXPECT_EQ(m.rotation, dofs(0, 0, 3));
}

TEST(PhysicalStates, SquarePegInABlindHoleAtTheBottom) {
  std::vector<ContactElement> c = walls(ex) + walls(ey);
  for (double x : {-1.0, 1.0})
    for (double y : {-1.0, 1.0}) c.push_back(vf(V(x, y, -1), ez));
  const auto m = analyze_motion(c);
  EXPECT_EQ(m.translation, dofs(0, 1, 2));  // only back out along the axis
  EXPECT_EQ(m.rotation, dofs(0, 0, 3));
  EXPECT_EQ(m.motion, dofs(0, 1, 5));
}

TEST(PhysicalStates, EdgeEdgeCrossing) {
  // The grasped edge along x above an environment edge along y; n = e1 x e2 points up.
  ContactElement e{ContactType::kEdgeEdge, V(0, 0, 0), ez, ex, ey};
  const auto m = analyze_motion({e});
  EXPECT_EQ(m.translation, dofs(2, 1, 0));
  EXPECT_EQ(m.motion, dofs(5, 1, 0));
}

TEST(PhysicalStates, BadElementsAreRejectedWithTheReason) {
  EXPECT_THROW(analyze_motion({vf(V(0, 0, 0), V(0, 0, 0))}), std::invalid_argument);
  ContactElement nan = vf(V(0, 0, 0), ez);
  nan.point.x() = std::nan("");
  EXPECT_THROW(analyze_motion({nan}), std::invalid_argument);
  ContactElement parallel{ContactType::kEdgeEdge, V(0, 0, 0), ez, ex, ex};
  try {
    analyze_motion({vf(V(0, 0, 0), ez), parallel});
    FAIL();
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("contact 1"), std::string::npos);
    EXPECT_NE(std::string(err.what()).find("parallel"), std::string::npos);
  }
}

// ---- Invariances -----------------------------------------------------------------------------

std::vector<ContactElement> random_relation(std::mt19937& rng) {
  std::uniform_int_distribution<int> pick(0, 9);
  std::vector<std::vector<ContactElement>> library = {
      plates_clamp_z(),
      clamped_edge(),
      couple(V(1, 0, 0), ez),
      couple(V(0, 1, 0), ex),
      walls(ex),
      walls(ey),
      {vf(V(0.3, 0.1, 0), ez)},
      {fv(V(0.2, -0.4, 0.1), ey)},
      {ContactElement{ContactType::kEdgeEdge, V(0.1, 0.1, 0.1), ez, ex, ey}},
      {vf(V(0, 0, 0), ex), vf(V(0, 0, 0), ey), vf(V(0, 0, 0), -(ex + ey).normalized())}};
  std::vector<ContactElement> out;
  const int parts = 1 + pick(rng) % 3;
  for (int i = 0; i < parts; ++i) out = out + library[static_cast<size_t>(pick(rng))];
  return out;
}

ContactElement moved(const ContactElement& e, const Eigen::Isometry3d& t) {
  ContactElement m = e;
  m.point = t * e.point;
  m.normal = t.linear() * e.normal;
  m.edge_grasped = t.linear() * e.edge_grasped;
  m.edge_environment = t.linear() * e.edge_environment;
  return m;
}

TEST(Invariance, RigidMotionOfTheSceneAndOriginDoNotChangeTheAnalysis) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const auto relation = random_relation(rng);
    const auto expected = analyze_motion(relation);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    t.translation() = V(u(rng), u(rng), u(rng)) * 5.0;  // far from the origin, too
    std::vector<ContactElement> moved_relation;
    for (const auto& e : relation) moved_relation.push_back(moved(e, t));
    EXPECT_EQ(analyze_motion(moved_relation), expected) << "trial " << trial;
  }
}

TEST(Invariance, OrderDuplicatesAndRedundantContactsDoNotChangeTheAnalysis) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    auto relation = random_relation(rng);
    const auto expected = analyze_motion(relation);
    auto shuffled = relation;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    EXPECT_EQ(analyze_motion(shuffled), expected) << "order, trial " << trial;
    auto duplicated = relation;
    duplicated.push_back(relation[static_cast<size_t>(trial) % relation.size()]);
    EXPECT_EQ(analyze_motion(duplicated), expected) << "duplicate, trial " << trial;
  }
  // A redundant contact: a third point on the edge between two vertex-face contacts on the
  // same face adds nothing.
  std::vector<ContactElement> two = {vf(V(0, 0, 0), ez), vf(V(1, 0, 0), ez)};
  auto three = two;
  three.push_back(vf(V(0.5, 0, 0), ez));
  EXPECT_EQ(analyze_motion(three), analyze_motion(two));
}

TEST(Invariance, SceneScaleDoesNotChangeTheAnalysis) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const auto relation = random_relation(rng);
    for (double scale : {1e-3, 1e3}) {
      auto scaled = relation;
      for (auto& e : scaled) e.point *= scale;
      EXPECT_EQ(analyze_motion(scaled), analyze_motion(relation)) << "scale " << scale;
    }
  }
}

}  // namespace
}  // namespace mitori::contact
