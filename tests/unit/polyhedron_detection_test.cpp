// The shipped CAD models load and validate; bad models are rejected with what is wrong; the
// contact relations of the peg-in-hole states come out of real poses, and their analysis is
// the one derived by hand.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mitori/contact/detection.hpp"
#include "support/peg_in_hole.hpp"

namespace mitori::contact {
namespace {

using ::testing::HasSubstr;
using V = Eigen::Vector3d;

const Polyhedron& peg() { return testing::peg_model(); }
const Polyhedron& block() { return testing::block_model(); }

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = V(x, y, z);
  return t;
}

constexpr double kTolerance = 1e-4;  // 0.1 mm

TEST(Polyhedron, ShippedModelsHaveTheirDimensions) {
  EXPECT_NEAR(peg().volume(), 0.03 * 0.03 * 0.08, 1e-12);
  EXPECT_NEAR(block().volume(), 0.1 * 0.1 * 0.06 - 0.03 * 0.03 * 0.04, 1e-12);
  int convex = 0, concave = 0, flat = 0;
  for (const auto& e : block().edges) {
    convex += e.kind == EdgeKind::kConvex;
    concave += e.kind == EdgeKind::kConcave;
    flat += e.kind == EdgeKind::kFlat;
  }
  EXPECT_EQ(convex, 16);  // the outer box and the hole's rim
  EXPECT_EQ(concave, 8);  // the hole's vertical corners and its bottom
  EXPECT_EQ(flat, 4);     // between the four pieces of the top face
  for (bool c : peg().convex_vertex) EXPECT_TRUE(c);
}

std::string load_error(const std::string& off) {
  try {
    Polyhedron::parse_off(off, "bad.off");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

const char* kTetrahedron = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

TEST(Polyhedron, AGoodTetrahedronLoads) { EXPECT_EQ(load_error(kTetrahedron), ""); }

TEST(Polyhedron, BadModelsAreRejectedWithWhatIsWrong) {
  EXPECT_THAT(load_error("PLY\n"), HasSubstr("OFF header"));
  EXPECT_THAT(load_error("OFF\n4 4 0\n0 0 0\n1 0 0\n"), HasSubstr("file ends"));
  EXPECT_THAT(load_error("OFF\n4 4 0\n0 0 0\n1 0 x\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n"),
              HasSubstr("bad.off:4: expected 'x y z'"));
  // One face reversed: inconsistent orientation.
  EXPECT_THAT(load_error("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 1 2 3\n3 0 3 2\n"),
              HasSubstr("runs the same way"));
  // All faces reversed: inward normals.
  EXPECT_THAT(load_error("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 3 1\n3 1 3 2\n3 0 2 3\n"),
              HasSubstr("inward"));
  // A face missing: not closed.
  EXPECT_THAT(load_error("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 1 2\n"),
              ::testing::AnyOf(HasSubstr("not closed"), HasSubstr("runs the same way")));
  EXPECT_THAT(load_error("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 7\n3 0 1 3\n3 1 2 3\n3 0 3 2\n"),
              HasSubstr("out of range"));
  EXPECT_THAT(load_error("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 2\n3 0 1 3\n3 1 2 3\n3 0 3 2\n"),
              HasSubstr("repeated"));
  EXPECT_THROW(Polyhedron::load("/nonexistent.off"), ModelError);
}

TEST(Polyhedron, NonPlanarAndNonConvexFacesAreRejected) {
  // A cube whose top face has one corner lifted.
  const char* warped =
      "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1.2\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";
  EXPECT_THAT(load_error(warped), HasSubstr("not planar"));
}

MotionAnalysis analyze_at(const Eigen::Isometry3d& peg_pose) {
  const auto relation = detect_contacts(peg(), peg_pose, block(), Eigen::Isometry3d::Identity(), kTolerance);
  EXPECT_FALSE(relation.singular());
  return analyze_relation(relation).dofs;
}

TEST(PegInHole, FreeInTheAir) {
  const auto relation = detect_contacts(peg(), at(0, 0.2, 0.2), block(), Eigen::Isometry3d::Identity(), kTolerance);
  EXPECT_TRUE(relation.contacts.empty());
  EXPECT_EQ(analyze_relation(relation).dofs.rotation, (DofCounts{3, 0, 0}));
}

TEST(PegInHole, StandingOnTheTopFace) {
  const auto relation = detect_contacts(peg(), at(0.032, 0, 0.06), block(), Eigen::Isometry3d::Identity(), kTolerance);
  ASSERT_EQ(relation.contacts.size(), 4u);  // the peg's four bottom corners
  for (const auto& c : relation.contacts) {
    EXPECT_EQ(c.element.type, ContactType::kVertexFace);
    EXPECT_NEAR(c.element.normal.z(), 1.0, 1e-12);
  }
  const auto m = analyze_at(at(0.032, 0, 0.06));
  EXPECT_EQ(m.translation, (DofCounts{2, 1, 0}));
  EXPECT_EQ(m.rotation, (DofCounts{1, 2, 0}));
}

TEST(PegInHole, EnteringTheHole) {
  const auto m = analyze_at(at(0, 0, 0.04));
  EXPECT_EQ(m.translation, (DofCounts{1, 0, 2}));  // along the hole's axis, both ways
  EXPECT_EQ(m.rotation, (DofCounts{0, 0, 3}));     // a square peg in a square hole
  EXPECT_EQ(m.motion, (DofCounts{1, 0, 5}));
}

TEST(PegInHole, AtTheBottom) {
  const auto m = analyze_at(at(0, 0, 0.02));
  EXPECT_EQ(m.translation, (DofCounts{0, 1, 2}));  // only back out
  EXPECT_EQ(m.rotation, (DofCounts{0, 0, 3}));
  EXPECT_EQ(m.motion, (DofCounts{0, 1, 5}));
}

TEST(PegInHole, TheSameStatesInAMovedAndTurnedScene) {
  Eigen::Isometry3d world_T_block = Eigen::Isometry3d::Identity();
  world_T_block.linear() = Eigen::AngleAxisd(0.7, V(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  world_T_block.translation() = V(1.2, -0.4, 0.9);
  for (const auto& peg_in_block : {at(0.032, 0, 0.06), at(0, 0, 0.04), at(0, 0, 0.02)}) {
    const auto here = analyze_at(peg_in_block);
    const auto relation = detect_contacts(peg(), world_T_block * peg_in_block, block(), world_T_block, kTolerance);
    EXPECT_EQ(analyze_relation(relation).dofs, here);
  }
}

TEST(PegInHole, ACornerOnTheTopEdgeIsSingular) {
  // The peg tilted about x, resting on one bottom corner on the block's outer top edge y = -0.05.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(0.3, V::UnitX()) * Eigen::AngleAxisd(0.2, V::UnitY())).toRotationMatrix();
  const V corner_in_peg(0.015, -0.015, 0.0);
  // Put that corner at (0.01, -0.05, 0.06), on the edge, with the rest of the peg above the block.
  pose.translation() = V(0.01, -0.05, 0.06) - pose.linear() * corner_in_peg;
  const auto relation = detect_contacts(peg(), pose, block(), Eigen::Isometry3d::Identity(), kTolerance);
  ASSERT_TRUE(relation.singular());
  ASSERT_EQ(relation.contacts.size(), 2u);  // against the top face and the side face, either-or
  const auto a = analyze_relation(relation);
  EXPECT_TRUE(a.singular);
  // With the singular contact removed nothing restrains the peg (2.19) ...
  EXPECT_EQ(a.dofs.motion, (DofCounts{6, 0, 0}));
  // ... but two directions are restricted (2.20), both truly singular-maintaining (2.21).
  EXPECT_EQ(a.restricted_motion, 2);
  EXPECT_EQ(a.true_singular_maintaining_motion, 2);
}

// The peg lying on one of its long edges (turned 45 degrees about x), that edge horizontal at
// the block's top height and turned 0.6 rad about z, its middle on the block's outer top edge
// x = 0.05.
Eigen::Isometry3d edge_on_the_rim() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(0.6, V::UnitZ()) * Eigen::AngleAxisd(M_PI / 4, V::UnitX())).toRotationMatrix();
  pose.translation() = V(0.05, 0, 0.06) - pose.linear() * V(0.0, -0.015, 0.0);
  return pose;
}

TEST(EdgeEdge, AnEdgeOnAFaceAndAcrossItsBorderIsVertexFacePlusEdgeEdge) {
  // Edge-face contact (thesis 2.3.1): the edge's end on the top face is a vertex-face element,
  // and where the edge leaves the face across the block's edge, an edge-edge element.
  const auto relation = detect_contacts(peg(), edge_on_the_rim(), block(), Eigen::Isometry3d::Identity(), kTolerance);
  ASSERT_EQ(relation.contacts.size(), 2u);
  EXPECT_EQ(relation.contacts[0].element.type, ContactType::kVertexFace);
  EXPECT_EQ(relation.contacts[1].element.type, ContactType::kEdgeEdge);
  EXPECT_NEAR(relation.contacts[1].element.point.x(), 0.05, 1e-9);
}

TEST(EdgeEdge, CrossingEdgesGiveOneEdgeEdgeElement) {
  // Tip the peg about the crossing point so the part of its edge over the top face lifts off.
  const V pivot(0.05, 0, 0.06);
  const Eigen::Isometry3d lying = edge_on_the_rim();
  const V along = lying.linear() * V::UnitX();
  const V across = V::UnitZ().cross(along).normalized();
  const V inner_end = lying * peg().vertices[0];
  double angle = 0.2;
  if ((Eigen::AngleAxisd(angle, across) * (inner_end - pivot)).z() < 0) angle = -angle;
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
  tip.translate(pivot).rotate(Eigen::AngleAxisd(angle, across)).translate(-pivot);
  const auto relation = detect_contacts(peg(), tip * lying, block(), Eigen::Isometry3d::Identity(), kTolerance);
  ASSERT_EQ(relation.contacts.size(), 1u);
  const auto& c = relation.contacts[0].element;
  EXPECT_EQ(c.type, ContactType::kEdgeEdge);
  EXPECT_GT(c.normal.dot(V(1, 0, 1).normalized()), 0.0);  // toward the peg, out of the block
  EXPECT_NEAR(c.point.x(), 0.05, 1e-9);
  EXPECT_NEAR(c.point.z(), 0.06, 1e-9);
  const auto m = analyze_relation(relation).dofs;
  EXPECT_EQ(m.translation, (DofCounts{2, 1, 0}));
  EXPECT_EQ(m.motion, (DofCounts{5, 1, 0}));
}

}  // namespace
}  // namespace mitori::contact
