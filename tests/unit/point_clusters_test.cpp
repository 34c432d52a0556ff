// Clusters of points joined by short steps: the grasped part's points are told from those of
// the hand that let go of it by the gap between them, not by their class.
#include <gtest/gtest.h>

#include <vector>

#include "mitori/perception/point_clusters.hpp"

namespace mitori::perception {
namespace {

using V = Eigen::Vector3d;

// A square patch of points `spacing` apart in the plane z = `z`, its corner at (x0, y0).
std::vector<V> patch(double x0, double y0, double z, int n, double spacing) {
  std::vector<V> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out.emplace_back(x0 + i * spacing, y0 + j * spacing, z);
  return out;
}

TEST(PointClusters, PatchesApartByMoreThanTheLinkAreTwoClusters) {
  std::vector<V> points = patch(0.0, 0.0, 0.0, 10, 0.002);
  const auto hand = patch(0.05, 0.0, 0.03, 10, 0.002);
  points.insert(points.end(), hand.begin(), hand.end());

  const auto labels = cluster_labels(points, 0.005);

  for (size_t i = 0; i < 100; ++i) EXPECT_EQ(labels[i], 0);
  for (size_t i = 100; i < 200; ++i) EXPECT_EQ(labels[i], 1);
}

TEST(PointClusters, AChainOfShortStepsIsOneCluster) {
  std::vector<V> points;
  for (int i = 0; i < 50; ++i) points.emplace_back(0.004 * i, 0.0, 0.0);

  const auto labels = cluster_labels(points, 0.005);

  for (const int l : labels) EXPECT_EQ(l, 0);
}

TEST(PointClusters, OnlyTheClustersNearTheCentreAreKeptWhole) {
  std::vector<V> points = patch(0.0, 0.0, 0.0, 10, 0.002);  // reaches 18 mm from the centre
  const auto hand = patch(0.05, 0.0, 0.03, 10, 0.002);
  points.insert(points.end(), hand.begin(), hand.end());
  std::vector<V> near;

  clusters_near(points, 0.005, V(0.0, 0.0, 0.0), 0.005, near);

  ASSERT_EQ(near.size(), 100u);  // the part's patch whole, though most of it lies beyond 5 mm
  for (const auto& p : near) EXPECT_LT(p.x(), 0.03);
}

TEST(PointClusters, NothingNearTheCentreGivesNothing) {
  const auto points = patch(0.05, 0.0, 0.03, 10, 0.002);
  std::vector<V> near;

  clusters_near(points, 0.005, V(0.0, 0.0, 0.0), 0.01, near);

  EXPECT_TRUE(near.empty());
}

}  // namespace
}  // namespace mitori::perception
