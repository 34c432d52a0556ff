// The shipped models as solids: closest points, inside or not (the hole is outside the
// block), points along the edges, and the motions that map each model onto itself.
#include <gtest/gtest.h>

#include "mitori/contact/solid.hpp"
#include "support/peg_in_hole.hpp"

namespace mitori::contact {
namespace {

using V = Eigen::Vector3d;

const Polyhedron& peg() { return testing::peg_model(); }
const Polyhedron& block() { return testing::block_model(); }

TEST(Solid, ClosestPointOnAFaceIsInsideOrOnItsBorder) {
  // Face 0 is the peg's bottom (z = 0, 30 mm square centred on the axis).
  EXPECT_TRUE(closest_point_on_face(peg(), 0, V(0.005, -0.004, -0.01)).isApprox(V(0.005, -0.004, 0)));
  EXPECT_TRUE(closest_point_on_face(peg(), 0, V(0.03, 0.0, -0.01)).isApprox(V(0.015, 0.0, 0)));
  EXPECT_TRUE(closest_point_on_face(peg(), 0, V(0.03, 0.04, 0.01)).isApprox(V(0.015, 0.015, 0)));
}

TEST(Solid, ClosestSurfacePointOfAPointInsideIsOnTheNearestWall) {
  const auto s = closest_surface_point(block(), V(0.0, 0.018, 0.05));  // 3 mm into the wall at y = +15 mm
  EXPECT_NEAR(s.distance, 0.003, 1e-9);
  EXPECT_TRUE(s.point.isApprox(V(0.0, 0.015, 0.05)));
  EXPECT_TRUE(s.normal.isApprox(V(0, -1, 0)));
}

TEST(Solid, TheHoleIsNotInsideTheBlock) {
  EXPECT_TRUE(contains(block(), V(0.03, 0.03, 0.03)));
  EXPECT_TRUE(contains(block(), V(0.0, 0.0, 0.01)));    // under the hole's bottom
  EXPECT_FALSE(contains(block(), V(0.0, 0.0, 0.03)));   // in the hole
  EXPECT_FALSE(contains(block(), V(0.0, 0.0, 0.07)));   // above it
  EXPECT_FALSE(contains(block(), V(0.06, 0.0, 0.03)));  // beside the block
  EXPECT_TRUE(contains(peg(), V(0.0, 0.0, 0.04)));
  EXPECT_FALSE(contains(peg(), V(0.0, 0.0, 0.081)));
}

TEST(Solid, EdgeSamplesAreCloseEnoughAndOnTheEdges) {
  const auto samples = edge_samples(peg(), 0.005);
  // 8 edges of 30 mm (7 points each) and 4 of 80 mm (17 points each).
  EXPECT_EQ(samples.size(), 8u * 7u + 4u * 17u);
  for (const V& s : samples) EXPECT_NEAR(closest_surface_point(peg(), s).distance, 0.0, 1e-12);
}

TEST(Solid, TheSquarePegHasEightMotionsOntoItselfAndTheBlockFour) {
  const auto peg_turns = symmetries(peg());
  ASSERT_EQ(peg_turns.size(), 8u);
  EXPECT_TRUE(peg_turns.front().isApprox(Eigen::Isometry3d::Identity()));
  int end_for_end = 0;
  for (const auto& s : peg_turns) {
    EXPECT_NEAR(s.linear().determinant(), 1.0, 1e-9);
    // Every motion keeps the peg's centre where it is.
    EXPECT_TRUE((s * V(0, 0, 0.04)).isApprox(V(0, 0, 0.04)));
    end_for_end += (s.linear() * V::UnitZ()).z() < 0;
  }
  EXPECT_EQ(end_for_end, 4);
  EXPECT_EQ(symmetries(block()).size(), 4u);  // its hole has a bottom: no turning it over
}

TEST(Solid, TheYawPeriodIsTheSmallestTurnAboutTheAxis) {
  EXPECT_NEAR(yaw_period_rad(symmetries(peg())), M_PI / 2, 1e-9);
  EXPECT_NEAR(yaw_period_rad(symmetries(block())), M_PI / 2, 1e-9);
  // A turn about z by 120 degrees (and one tilting the axis, which does not count).
  const Eigen::Isometry3d third(Eigen::AngleAxisd(2 * M_PI / 3, V::UnitZ()));
  const Eigen::Isometry3d over(Eigen::AngleAxisd(M_PI, V::UnitX()));
  EXPECT_NEAR(yaw_period_rad({Eigen::Isometry3d::Identity(), third, third * third, over}), 2 * M_PI / 3, 1e-9);
  EXPECT_NEAR(yaw_period_rad({Eigen::Isometry3d::Identity(), over}), 2 * M_PI, 1e-9);  // no turn about z
}

// Found end for end (its origin at the top, its axis pointing down), the square peg is taken the
// way it goes in, its yaw as found; upright already, it stays as it is.
TEST(Solid, AFirstSightingEndForEndIsTakenUpright) {
  Eigen::Isometry3d found(Eigen::AngleAxisd(M_PI, V::UnitX()) * Eigen::AngleAxisd(0.3, V::UnitZ()));
  found.translation() = V(0.1, 0.2, 0.14);
  const Eigen::Isometry3d upright = upright_alike(found, symmetries(peg()), V::UnitZ());
  EXPECT_GT(upright.linear().col(2).z(), 1 - 1e-9);
  EXPECT_TRUE((upright * V(0, 0, 0.04)).isApprox(found * V(0, 0, 0.04)));  // the same solid
  EXPECT_NEAR(upright.translation().z(), 0.06, 1e-9);                      // its bottom below
  Eigen::Isometry3d turned(Eigen::AngleAxisd(0.3, V::UnitZ()));
  EXPECT_TRUE(upright_alike(turned, symmetries(peg()), V::UnitZ()).isApprox(turned));
}

}  // namespace
}  // namespace mitori::contact
