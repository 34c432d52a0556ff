// The weighted point-to-face ICP (thesis 3.3) on the thesis's peg: points seen by a camera on
// the peg's visible faces, with sensor noise and with the demonstrator's fingers among them.
#include <gtest/gtest.h>

#include <random>

#include "mitori/contact/solid.hpp"
#include "mitori/perception/model_faces.hpp"
#include "mitori/perception/surface_matcher.hpp"
#include "support/peg_in_hole.hpp"

namespace mitori::perception {
namespace {

using contact::Polyhedron;
using V = Eigen::Vector3d;
using testing::pose;
const Polyhedron& peg() { return testing::peg_model(); }

// Points on the faces of `model` at `truth` that face `camera`, about `spacing` apart, with
// Gaussian noise along the line of sight.
std::vector<V> visible_points(const Polyhedron& model, const Eigen::Isometry3d& truth, const V& camera, double spacing,
                              double noise_m, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, noise_m);
  std::vector<V> out;
  for (const auto& f : model.faces) {
    const V n = truth.linear() * f.normal;
    const V a = truth * model.vertices[static_cast<size_t>(f.vertices[0])];
    if (n.dot(camera - a) <= 0) continue;
    // Fan triangles of the convex face, sampled on a barycentric grid.
    for (size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      const V b = truth * model.vertices[static_cast<size_t>(f.vertices[k])];
      const V c = truth * model.vertices[static_cast<size_t>(f.vertices[k + 1])];
      const int steps = std::max(2, static_cast<int>(std::max((b - a).norm(), (c - a).norm()) / spacing));
      for (int i = 0; i <= steps; ++i)
        for (int j = 0; i + j <= steps; ++j) {
          const V p = a + (b - a) * i / steps + (c - a) * j / steps;
          out.push_back(p + (p - camera).normalized() * noise(rng));
        }
    }
  }
  return out;
}

// `truth` moved by a small error about its own origin.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& truth, const V& translation, const V& rotation_vector) {
  Eigen::Isometry3d p = truth;
  p.linear() = pose(V::Zero(), rotation_vector).linear() * truth.linear();
  p.translation() += translation;
  return p;
}

double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(SurfaceMatcher, RecoversThePoseFromNoisyVisiblePoints) {
  const V camera(0.0, -0.45, 1.4);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> mm(0.0, 0.003), deg(0.0, 3.0 * M_PI / 180.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Isometry3d truth = pose(V(0.6, -0.1, 0.8), V(0.1, -0.2, 0.3 + 0.1 * trial));
    const auto points = visible_points(peg(), truth, camera, 0.002, 0.0008, rng);
    const Eigen::Isometry3d start = perturbed(truth, V(mm(rng), mm(rng), mm(rng)), V(deg(rng), deg(rng), deg(rng)));
    const auto r = match_surface(peg(), points, start, camera);
    EXPECT_TRUE(r.converged) << trial;
    EXPECT_LT((r.world_T_model.translation() - truth.translation()).norm(), 0.0005) << trial;
    EXPECT_LT(angle_between(r.world_T_model, truth) * 180.0 / M_PI, 0.3) << trial;
    EXPECT_GT(r.inliers, static_cast<int>(points.size() * 9 / 10)) << trial;
    EXPECT_LT(r.fit_error_m, 0.0012) << trial;
  }
}

TEST(SurfaceMatcher, FingersOnThePegPullItLittle) {
  // The demonstrator's fingers: a slab of points 8 mm off the peg's upper sides, a fifth of all.
  const V camera(0.0, -0.45, 1.4);
  std::mt19937_64 rng(5);
  const Eigen::Isometry3d truth = pose(V(0.6, -0.1, 0.8), V(0.05, 0.1, 0.4));
  auto points = visible_points(peg(), truth, camera, 0.002, 0.0008, rng);
  const size_t peg_points = points.size();
  std::uniform_real_distribution<double> u(-0.02, 0.02), h(0.05, 0.08);
  for (size_t i = 0; i < peg_points / 4; ++i) points.push_back(truth * V(0.023, u(rng), h(rng)));
  const Eigen::Isometry3d start = perturbed(truth, V(0.002, -0.002, 0.002), V(0.03, -0.02, 0.02));
  const auto robust = match_surface(peg(), points, start, camera);
  EXPECT_LT((robust.world_T_model.translation() - truth.translation()).norm(), 0.001);
  EXPECT_LT(angle_between(robust.world_T_model, truth) * 180.0 / M_PI, 0.5);
  // Without the robust weights (a huge Tukey constant is plain least squares) the fingers win.
  MatchOptions plain;
  plain.tukey_c = 1e6;
  const auto least_squares = match_surface(peg(), points, start, camera, plain);
  EXPECT_GT((least_squares.world_T_model.translation() - truth.translation()).norm(),
            3 * (robust.world_T_model.translation() - truth.translation()).norm());
}

// The peg at the bottom of the hole (block at the origin): only its top face in view, which
// says nothing about where it stands across the hole. Started 3 mm into a wall, the match
// alone leaves it there; with the block as an obstacle it is pushed back into the hole.
TEST(SurfaceMatcher, AnObstacleKeepsThePegOutOfTheHolesWalls) {
  const V camera(0.0, 0.0, 1.2);  // straight above: the top face alone
  std::mt19937_64 rng(5);
  const Eigen::Isometry3d truth = pose(V(0, 0, 0.02), V::Zero());
  const auto points = visible_points(peg(), truth, camera, 0.002, 0.0003, rng);
  const Eigen::Isometry3d start = perturbed(truth, V(0.003, 0, 0), V::Zero());
  const auto alone = match_surface(peg(), points, start, camera);
  EXPECT_NEAR(alone.world_T_model.translation().x(), 0.003, 0.0005);
  const Separation separation(peg(), testing::block_model());
  const Obstacle block{&separation, Eigen::Isometry3d::Identity()};
  EXPECT_GT(separation.deepest(start, block.world_T_fixed), 0.0029);
  const auto kept_out = match_surface(peg(), points, start, camera, {}, &block);
  EXPECT_LT((kept_out.world_T_model.translation() - truth.translation()).norm(), 0.0005);
  EXPECT_LT(separation.deepest(kept_out.world_T_model, block.world_T_fixed), 0.0005);
}

TEST(Separation, FindsATiltedPegInTheWallsAndNoneUpright) {
  const Separation separation(peg(), testing::block_model());
  const Eigen::Isometry3d block = Eigen::Isometry3d::Identity();
  EXPECT_EQ(separation.overlaps(pose(V(0, 0, 0.02), V::Zero()), block, 0.0).size(), 0u);
  EXPECT_EQ(separation.overlaps(pose(V(0, 0, 0.07), V::Zero()), block, 0.0).size(), 0u);  // above the block
  // Tilted 2 degrees about x at the bottom: its top end leans into one wall, its bottom into
  // the other, and the rim's edge enters its side.
  const auto tilted = separation.overlaps(pose(V(0, 0, 0.02), V(0.035, 0, 0)), block, 0.0);
  EXPECT_GT(tilted.size(), 4u);
  EXPECT_GT(separation.deepest(pose(V(0, 0, 0.02), V(0.035, 0, 0)), block), 0.0005);
  for (const auto& o : tilted) {
    EXPECT_GT(o.depth, 0.0);
    EXPECT_NEAR(o.direction.norm(), 1.0, 1e-9);
  }
}

// The precomputed faces answer as libs/contact does (up to rounding): inside or not, and the
// nearest surface point, on the non-convex block and on the peg, over points around both.
TEST(ModelFaces, ContainsAndTheClosestSurfacePointAreLibsContacts) {
  std::mt19937_64 rng(7);
  for (const Polyhedron* model : {&peg(), &testing::block_model()}) {
    const ModelFaces faces(*model);
    const auto box = contact::bounding_box(*model);
    std::uniform_real_distribution<double> u(-0.1, 1.1);
    int inside = 0;
    for (int i = 0; i < 5000; ++i) {
      const V p = box.low + (box.high - box.low).cwiseProduct(V(u(rng), u(rng), u(rng)));
      const bool in = contact::contains(*model, p);
      EXPECT_EQ(faces.contains(p), in) << p.transpose();
      inside += in ? 1 : 0;
      const auto expected = contact::closest_surface_point(*model, p);
      const auto got = faces.closest_surface_point(p);
      EXPECT_NEAR(got.distance, expected.distance, 1e-12) << p.transpose();
      EXPECT_LT((got.point - expected.point).norm(), 1e-9) << p.transpose();
    }
    EXPECT_GT(inside, 100);  // the points were not all outside
  }
}

}  // namespace
}  // namespace mitori::perception
