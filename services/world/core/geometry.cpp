#include "mitori/world/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace mitori::world {

namespace {

using V = Eigen::Vector3d;
using V2 = Eigen::Vector2d;
using parts::Polygon2d;

double cross2(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

PegInHoleModels PegInHoleModels::load(const std::filesystem::path& models_dir) {
  PegInHoleModels m{
      contact::Polyhedron::load(models_dir / "peg.off"), contact::Polyhedron::load(models_dir / "block.off"), {}};
  m.geometry = PairGeometry::from_models(m.peg, m.block);
  return m;
}

namespace {

// Points along a to b at most spacing_m apart (b left out), when the segment comes within `reach`
// of `centre`.
struct Near {
  V centre = V::Zero();
  double reach = std::numeric_limits<double>::infinity();
};
void edge_points(const V& a, const V& b, double spacing_m, const Near& near, std::vector<V>* out) {
  const V ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((near.centre - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  if ((a + s * ab - near.centre).norm() > near.reach) return;
  const int steps = std::max(1, static_cast<int>(std::ceil(ab.norm() / spacing_m)));
  for (int i = 0; i < steps; ++i) out->push_back(a + ab * (static_cast<double>(i) / steps));
}

// Points along a prism's outline edges at heights z0 and z1 (once when they are equal) and, with
// Verticals::kAll, its vertical edges between them.
enum class Verticals { kNone, kAll };
void prism_points(const Polygon2d& section, const Eigen::Isometry3d& frame, double z0, double z1, Verticals verticals,
                  double spacing_m, const Near& near, std::vector<V>* out) {
  const size_t n = section.size();
  for (size_t i = 0; i < n; ++i) {
    const V2& a = section[i];
    const V2& b = section[(i + 1) % n];
    for (const double z : {z0, z1}) {
      edge_points(frame * V(a.x(), a.y(), z), frame * V(b.x(), b.y(), z), spacing_m, near, out);
      if (z1 == z0) break;
    }
    if (verticals == Verticals::kAll)
      edge_points(frame * V(a.x(), a.y(), z0), frame * V(a.x(), a.y(), z1), spacing_m, near, out);
  }
}

}  // namespace

double peg_penetration_m(const PairGeometry& g, const Eigen::Isometry3d& block_T_peg) {
  constexpr double kSpacingM = 0.5e-3;
  double depth = 0;
  std::vector<V> points;
  prism_points(g.peg_section_m, block_T_peg, 0, g.peg_length_m, Verticals::kAll, kSpacingM, {}, &points);
  for (const V& p : points) depth = std::max(depth, g.block_depth_m(p));
  // The block's convex edges near the peg, into the peg: the hole's mouth, its walls' vertical
  // edges where its section turns inward (the hole's reflex corners), its foot on the table when
  // it goes through, the outer box's edges.
  double reach2 = 0;
  for (const V2& s : g.peg_section_m) reach2 = std::max(reach2, s.squaredNorm());
  const Near near{block_T_peg * V(0, 0, g.peg_length_m / 2), std::hypot(std::sqrt(reach2), g.peg_length_m / 2)};
  points.clear();
  const double bottom = -g.hole_depth_m(), walls_top = g.wall_top_z_m() - g.top_z_m();  // hole frame
  prism_points(g.mouth_section_m(), g.block_T_hole, 0, 0, Verticals::kNone, kSpacingM, near, &points);
  const size_t n = g.hole_section_m.size();
  for (size_t i = 0; i < n; ++i) {
    const V2& a = g.hole_section_m[(i + n - 1) % n];
    const V2& b = g.hole_section_m[i];
    if (cross2(b - a, g.hole_section_m[(i + 1) % n] - b) < 0)
      edge_points(g.block_T_hole * V(b.x(), b.y(), bottom), g.block_T_hole * V(b.x(), b.y(), walls_top), kSpacingM,
                  near, &points);
  }
  if (g.hole_through)
    prism_points(g.hole_section_m, g.block_T_hole, bottom, bottom, Verticals::kNone, kSpacingM, near, &points);
  const V2 c = 0.5 * (g.block_min_m + g.block_max_m).head<2>();
  const V2 h = 0.5 * (g.block_max_m - g.block_min_m).head<2>();
  const Polygon2d outline{c + V2(-h.x(), -h.y()), c + V2(h.x(), -h.y()), c + V2(h.x(), h.y()), c + V2(-h.x(), h.y())};
  prism_points(outline, Eigen::Isometry3d::Identity(), g.block_min_m.z(), g.block_max_m.z(), Verticals::kAll, kSpacingM,
               near, &points);
  const Eigen::Isometry3d peg_T_block = block_T_peg.inverse();
  for (const V& p : points) depth = std::max(depth, g.peg_depth_m(peg_T_block * p));
  return depth;
}

}  // namespace mitori::world
