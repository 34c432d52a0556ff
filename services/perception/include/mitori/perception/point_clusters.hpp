// Which of a frame's points belong together: points joined by chains of neighbours no farther
// apart than a link distance (a few sample spacings) lie on one surface or on touching ones.
// The grasped part's class holds whatever moves near the table: after the release it holds the
// part in the hole and, a hand's width away, the withdrawing hand, a box of the part's size with
// more points on it. Pure: Eigen only.
#pragma once

#include <Eigen/Geometry>

#include <vector>

namespace mitori::perception {

// Each point's cluster, numbered from 0 in order of first appearance: two points share one when
// a chain of points with steps of at most `link_m` joins them. `link_m` > 0.
std::vector<int> cluster_labels(const std::vector<Eigen::Vector3d>& points, double link_m);

// Into `out`: the points of every cluster (cluster_labels at `link_m`) with a point within
// `radius_m` of `centre`; nothing when no point lies within it.
void clusters_near(const std::vector<Eigen::Vector3d>& points, double link_m, const Eigen::Vector3d& centre,
                   double radius_m, std::vector<Eigen::Vector3d>& out);

}  // namespace mitori::perception
