// Vision error correction by contact constraints (thesis 3.4) on the thesis's peg and block:
// each residual's linearisation against a numerical derivative, and measured poses with
// millimetre and degree errors corrected back onto the contact relation.
#include <gtest/gtest.h>

#include <random>

#include "mitori/contact/detection.hpp"
#include "mitori/task_recognition/pose_correction.hpp"
#include "support/peg_in_hole.hpp"

namespace mitori::task_recognition {
namespace {

using contact::ContactType;
using contact::DetectedContact;
using contact::Polyhedron;
using V = Eigen::Vector3d;
using testing::pose;
const Polyhedron& peg() { return testing::peg_model(); }
const Polyhedron& block() { return testing::block_model(); }

Eigen::Isometry3d world_T_block() { return pose(V(0.6, -0.1, 0.75), V(0, 0, 0.4)); }
// Peg poses of the thesis's states, in the block's frame (see transitions_test.cpp).
Eigen::Isometry3d on_top_face() { return world_T_block() * pose(V(0.032, 0, 0.06)); }
Eigen::Isometry3d at_the_bottom() { return world_T_block() * pose(V(0, 0, 0.02)); }

Eigen::Isometry3d moved(const Eigen::Isometry3d& p, const Eigen::Matrix<double, 6, 1>& q) {
  return pose(q.head<3>(), q.tail<3>()) * p;
}

double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// The residual's row against a central difference of the residual itself, per component of q.
void expect_row_is_derivative(const DetectedContact& c, const Eigen::Isometry3d& at) {
  const auto base = contact_residual(c, peg(), at, block(), world_T_block());
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::Zero();
    const double h = 1e-7;
    q(k) = h;
    const double plus = contact_residual(c, peg(), moved(at, q), block(), world_T_block()).value;
    q(k) = -h;
    const double minus = contact_residual(c, peg(), moved(at, q), block(), world_T_block()).value;
    EXPECT_NEAR(base.row(k), (plus - minus) / (2 * h), 1e-6)
        << "type " << static_cast<int>(c.element.type) << " component " << k;
  }
}

TEST(PoseCorrection, EachResidualsRowIsItsDerivative) {
  // One contact of each type, in poses where detection finds them.
  const auto relations = {contact::detect_contacts(peg(), on_top_face(), block(), world_T_block(), 1e-4),
                          contact::detect_contacts(peg(), at_the_bottom(), block(), world_T_block(), 1e-4)};
  std::set<ContactType> seen;
  // A tilted, shifted peg as the linearisation point, so no term vanishes by symmetry.
  const Eigen::Isometry3d at = pose(V(0.001, -0.002, 0.0015), V(0.01, -0.02, 0.015)) * on_top_face();
  for (const auto& relation : relations)
    for (const auto& c : relation.contacts) {
      seen.insert(c.element.type);
      expect_row_is_derivative(c, at);
    }
  EXPECT_TRUE(seen.count(ContactType::kVertexFace));
  EXPECT_TRUE(seen.count(ContactType::kFaceVertex));
}

TEST(PoseCorrection, EdgeEdgeRowIsItsDerivative) {
  // Two skew edges: the peg's bottom edge along x over a block edge turned about z.
  DetectedContact c;
  c.element.type = ContactType::kEdgeEdge;
  int peg_edge = -1, block_edge = -1;
  for (size_t i = 0; i < peg().edges.size() && peg_edge < 0; ++i) {
    const auto& e = peg().edges[i];
    const V d = peg().vertices[static_cast<size_t>(e.b)] - peg().vertices[static_cast<size_t>(e.a)];
    if (std::abs(d.z()) < 1e-9 && std::abs(d.y()) < 1e-9) peg_edge = static_cast<int>(i);
  }
  for (size_t i = 0; i < block().edges.size() && block_edge < 0; ++i) {
    const auto& e = block().edges[i];
    const V d = block().vertices[static_cast<size_t>(e.b)] - block().vertices[static_cast<size_t>(e.a)];
    if (std::abs(d.z()) < 1e-9 && std::abs(d.x()) < 1e-9) block_edge = static_cast<int>(i);
  }
  ASSERT_GE(peg_edge, 0);
  ASSERT_GE(block_edge, 0);
  c.grasped_feature = peg_edge;
  c.environment_feature = block_edge;
  const Eigen::Isometry3d at = pose(V(0.01, 0.02, 0.07), V(0.05, 0.1, 0.3)) * world_T_block();
  expect_row_is_derivative(c, at);
}

TEST(PoseCorrection, APegOnTheTopFaceIsPutBackOnItAndKeepsItsFreeMotion) {
  const auto relation = contact::detect_contacts(peg(), on_top_face(), block(), world_T_block(), 1e-4);
  ASSERT_FALSE(relation.contacts.empty());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> mm(0.0, 0.001), deg(0.0, 1.0 * M_PI / 180.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix<double, 6, 1> error =
        (Eigen::Matrix<double, 6, 1>() << mm(rng), mm(rng), mm(rng), deg(rng), deg(rng), deg(rng)).finished();
    const Eigen::Isometry3d measured = moved(on_top_face(), error);
    const auto result = correct_pose(relation, peg(), measured, block(), world_T_block());
    ASSERT_TRUE(result.converged) << trial;
    EXPECT_EQ(result.rank, 3) << "face on face fixes height and two tilts";
    EXPECT_LT(result.rms_after_m, 1e-9);
    EXPECT_GT(result.rms_before_m, 1e-5);
    // Height and tilt are the truth's again; sliding along the face and turning about its
    // normal stay as measured (no contact says anything about them).
    const Eigen::Isometry3d block_T_true = world_T_block().inverse() * on_top_face();
    const Eigen::Isometry3d block_T_corrected = world_T_block().inverse() * result.world_T_grasped;
    EXPECT_NEAR(block_T_corrected.translation().z(), block_T_true.translation().z(), 1e-9);
    EXPECT_NEAR(block_T_corrected.linear().col(2).dot(V::UnitZ()), 1.0, 1e-12);
    // Straightening the tilt turns the peg about its contacts: the centre of its bottom face
    // (on the top face) moves along the face by the tilt's second-order amount only.
    const Eigen::Isometry3d block_T_measured = world_T_block().inverse() * measured;
    EXPECT_LT((block_T_corrected.translation() - block_T_measured.translation()).head<2>().norm(), 0.0005) << trial;
  }
}

TEST(PoseCorrection, APegAtTheBottomOfTheHoleIsFullyRecovered) {
  const auto relation = contact::detect_contacts(peg(), at_the_bottom(), block(), world_T_block(), 1e-4);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> mm(0.0, 0.001), deg(0.0, 1.0 * M_PI / 180.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix<double, 6, 1> error =
        (Eigen::Matrix<double, 6, 1>() << mm(rng), mm(rng), mm(rng), deg(rng), deg(rng), deg(rng)).finished();
    const auto result = correct_pose(relation, peg(), moved(at_the_bottom(), error), block(), world_T_block());
    ASSERT_TRUE(result.converged) << trial;
    EXPECT_EQ(result.rank, 6) << "a zero-clearance hole with a bottom leaves no motion";
    EXPECT_LT((result.world_T_grasped.translation() - at_the_bottom().translation()).norm(), 1e-9);
    EXPECT_LT(angle_between(result.world_T_grasped, at_the_bottom()), 1e-9);
  }
}

// The catalogue's through-hole pair: a 25 mm square peg in a hole 0.05 mm wider on each side,
// with no bottom.
const Polyhedron& through_peg() { return testing::catalogue_model("through_hole", "peg.off"); }
const Polyhedron& through_block() { return testing::catalogue_model("through_hole", "block.off"); }

TEST(PoseCorrection, APegInAThroughHoleStaysAtTheDepthVisionSawAndGoesNoFartherThanItsError) {
  // Halfway in: the peg's lower corners on the walls, the rim's corners on its faces. Nothing
  // says how deep it is, and with a clearance the elements cannot all hold at once; vision's
  // tilt makes its side faces "fix" the depth by a few hundredths of a unit.
  const Eigen::Isometry3d truth = world_T_block() * pose(V(0.00002, -0.00001, 0.015));
  std::mt19937_64 rng(13);
  std::normal_distribution<double> mm(0.0, 0.0003), deg(0.0, 0.5 * M_PI / 180.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix<double, 6, 1> error =
        (Eigen::Matrix<double, 6, 1>() << mm(rng), mm(rng), mm(rng), deg(rng), deg(rng), deg(rng)).finished();
    // The error about the peg's own origin (the centre of its bottom face), as vision's is.
    const Eigen::Isometry3d measured = truth * pose(error.head<3>(), error.tail<3>());
    const auto relation = contact::detect_contacts(through_peg(), measured, through_block(), world_T_block(), 0.0011);
    ASSERT_FALSE(relation.contacts.empty()) << trial;
    const auto result = correct_pose(relation, through_peg(), measured, through_block(), world_T_block());
    ASSERT_TRUE(result.converged) << trial;
    EXPECT_LE(result.rank, 5) << trial << ": the depth is free";
    const Eigen::Isometry3d block_T_measured = world_T_block().inverse() * measured;
    const Eigen::Isometry3d block_T_corrected = world_T_block().inverse() * result.world_T_grasped;
    EXPECT_NEAR(block_T_corrected.translation().z(), block_T_measured.translation().z(), 1e-4) << trial;
    EXPECT_LT((result.world_T_grasped.translation() - truth.translation()).norm(), 0.002) << trial;
  }
}

TEST(PoseCorrection, NoContactLeavesThePoseAsMeasured) {
  const Eigen::Isometry3d measured = world_T_block() * pose(V(0.03, 0, 0.2));
  const auto relation = contact::detect_contacts(peg(), measured, block(), world_T_block(), 1e-4);
  ASSERT_TRUE(relation.contacts.empty());
  const auto result = correct_pose(relation, peg(), measured, block(), world_T_block());
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.rank, 0);
  EXPECT_TRUE(result.world_T_grasped.isApprox(measured));
}

}  // namespace
}  // namespace mitori::task_recognition
