#include "mitori/perception/point_clusters.hpp"

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace mitori::perception {

namespace {

using V = Eigen::Vector3d;

// Union-find over point indices, with path halving.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), size_t{0}); }
  size_t root(size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void join(size_t a, size_t b) {
    a = root(a);
    b = root(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<size_t> parent_;
};

// A cubic cell of the link's size, packed into one key: a point's neighbours within the link
// lie in its own cell or the 26 around it.
struct Cell {
  int64_t x, y, z;
  static Cell of(const V& p, double size) {
    return {static_cast<int64_t>(std::floor(p.x() / size)), static_cast<int64_t>(std::floor(p.y() / size)),
            static_cast<int64_t>(std::floor(p.z() / size))};
  }
  // 21 bits per axis: a cell of a millimetre spans two kilometres, far more than a camera sees.
  uint64_t key() const {
    constexpr int64_t kMask = (int64_t{1} << 21) - 1;
    return static_cast<uint64_t>(((x & kMask) << 42) | ((y & kMask) << 21) | (z & kMask));
  }
};

}  // namespace

std::vector<int> cluster_labels(const std::vector<V>& points, double link_m) {
  std::unordered_map<uint64_t, std::vector<size_t>> cells;
  cells.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) cells[Cell::of(points[i], link_m).key()].push_back(i);
  DisjointSets sets(points.size());
  const double link2 = link_m * link_m;
  for (size_t i = 0; i < points.size(); ++i) {
    const Cell c = Cell::of(points[i], link_m);
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(Cell{c.x + dx, c.y + dy, c.z + dz}.key());
          if (it == cells.end()) continue;
          for (const size_t j : it->second)
            if (j < i && (points[i] - points[j]).squaredNorm() <= link2) sets.join(i, j);
        }
  }
  std::vector<int> labels(points.size(), -1);
  std::unordered_map<size_t, int> number_of_root;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto [it, added] = number_of_root.try_emplace(sets.root(i), static_cast<int>(number_of_root.size()));
    labels[i] = it->second;
  }
  return labels;
}

void clusters_near(const std::vector<V>& points, double link_m, const V& centre, double radius_m, std::vector<V>& out) {
  out.clear();
  const std::vector<int> labels = cluster_labels(points, link_m);
  std::vector<bool> near(points.size(), false);
  for (size_t i = 0; i < points.size(); ++i)
    if ((points[i] - centre).squaredNorm() <= radius_m * radius_m) near[static_cast<size_t>(labels[i])] = true;
  for (size_t i = 0; i < points.size(); ++i)
    if (near[static_cast<size_t>(labels[i])]) out.push_back(points[i]);
}

}  // namespace mitori::perception
