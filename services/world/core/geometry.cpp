#include "mitori/world/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace mitori::world {

namespace {

using V = Eigen::Vector3d;

constexpr double kLengthEps = 1e-9;  // m: model coordinates are given to the micrometre or better

[[noreturn]] void fail(const contact::Polyhedron& model, const std::string& what) {
  throw contact::ModelError(model.name + ": " + what);
}

void bounds(const contact::Polyhedron& model, V* lo, V* hi) {
  *lo = V::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (const auto& v : model.vertices) {
    *lo = lo->cwiseMin(v);
    *hi = hi->cwiseMax(v);
  }
}

std::string mm(double m) {
  std::ostringstream s;
  s << m * 1e3 << " mm";
  return s.str();
}

// Exact penetration depth of two boxes by the separating-axis test: the smallest overlap of
// their projections over the 15 candidate axes (3 + 3 face normals, 9 edge cross products).
double box_penetration(const V& ca, const Eigen::Matrix3d& ra, const V& ha, const V& cb, const Eigen::Matrix3d& rb,
                       const V& hb) {
  std::array<V, 15> axes;
  size_t n = 0;
  for (int i = 0; i < 3; ++i) axes[n++] = ra.col(i);
  for (int i = 0; i < 3; ++i) axes[n++] = rb.col(i);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) axes[n++] = ra.col(i).cross(rb.col(j));
  double depth = std::numeric_limits<double>::infinity();
  for (const V& axis : axes) {
    const double len = axis.norm();
    if (len < 1e-9) continue;  // parallel edges: covered by the face normals
    const V l = axis / len;
    double radius = 0;
    for (int i = 0; i < 3; ++i) radius += ha(i) * std::abs(l.dot(ra.col(i))) + hb(i) * std::abs(l.dot(rb.col(i)));
    const double overlap = radius - std::abs(l.dot(cb - ca));
    if (overlap <= 0) return 0;  // separated (or touching) along this axis
    depth = std::min(depth, overlap);
  }
  return depth;
}

}  // namespace

PegInHoleGeometry PegInHoleGeometry::from_models(const contact::Polyhedron& peg, const contact::Polyhedron& block) {
  PegInHoleGeometry g;
  V lo, hi;
  bounds(peg, &lo, &hi);
  if (std::abs(lo.z()) > kLengthEps || std::abs(lo.x() + hi.x()) > kLengthEps || std::abs(lo.y() + hi.y()) > kLengthEps)
    fail(peg, "the peg's origin must be the centre of its bottom face (its bounds are x " + mm(lo.x()) + ".." +
                  mm(hi.x()) + ", y " + mm(lo.y()) + ".." + mm(hi.y()) + ", z " + mm(lo.z()) + ".." + mm(hi.z()) + ")");
  const V size = hi - lo;
  if (std::abs(peg.volume() - size.prod()) > 1e-9 * size.prod())
    fail(peg, "the peg must be a rectangular prism (its volume is not that of its bounding box)");
  g.peg_half_x_m = size.x() / 2;
  g.peg_half_y_m = size.y() / 2;
  g.peg_length_m = size.z();

  bounds(block, &g.block_min_m, &g.block_max_m);
  const double top = g.block_max_m.z();
  // The hole's bottom: the faces that look up from below the top face.
  V hole_lo = V::Constant(std::numeric_limits<double>::infinity());
  V hole_hi = -hole_lo;
  int bottoms = 0;
  for (const auto& f : block.faces) {
    if (f.normal.z() < 1 - 1e-9 || f.offset > top - 1e-6) continue;
    ++bottoms;
    for (int i : f.vertices) {
      hole_lo = hole_lo.cwiseMin(block.vertices[static_cast<size_t>(i)]);
      hole_hi = hole_hi.cwiseMax(block.vertices[static_cast<size_t>(i)]);
    }
  }
  if (bottoms == 0) fail(block, "no hole: no face looks up from below the top face");
  if (hole_hi.z() - hole_lo.z() > kLengthEps) fail(block, "the hole's bottom is not level");
  g.hole_centre_m = 0.5 * (hole_lo + hole_hi).head<2>();
  g.hole_half_x_m = (hole_hi.x() - hole_lo.x()) / 2;
  g.hole_half_y_m = (hole_hi.y() - hole_lo.y()) / 2;
  g.hole_bottom_z_m = hole_lo.z();
  const V outer = g.block_max_m - g.block_min_m;
  const double hole_volume = 4 * g.hole_half_x_m * g.hole_half_y_m * g.hole_depth_m();
  if (std::abs(block.volume() - (outer.prod() - hole_volume)) > 1e-9 * outer.prod())
    fail(block, "the block must be a box with one box-shaped blind hole (its volume does not match)");
  if (hole_lo.x() <= g.block_min_m.x() || hole_hi.x() >= g.block_max_m.x() || hole_lo.y() <= g.block_min_m.y() ||
      hole_hi.y() >= g.block_max_m.y() || g.hole_bottom_z_m <= g.block_min_m.z())
    fail(block, "the hole must lie inside the block");
  if (g.peg_half_x_m > g.hole_half_x_m + kLengthEps || g.peg_half_y_m > g.hole_half_y_m + kLengthEps)
    fail(peg, "the peg (" + mm(size.x()) + " x " + mm(size.y()) + ") does not fit the hole (" +
                  mm(2 * g.hole_half_x_m) + " x " + mm(2 * g.hole_half_y_m) + ")");
  if (g.peg_length_m <= g.hole_depth_m())
    fail(peg,
         "the peg (" + mm(g.peg_length_m) + ") must be longer than the hole is deep (" + mm(g.hole_depth_m()) + ")");
  return g;
}

std::vector<AlignedBox> PegInHoleGeometry::block_pieces() const {
  auto box = [](const V& a, const V& b) { return AlignedBox{0.5 * (a + b), 0.5 * (b - a)}; };
  const V& lo = block_min_m;
  const V& hi = block_max_m;
  const double hx0 = hole_centre_m.x() - hole_half_x_m, hx1 = hole_centre_m.x() + hole_half_x_m;
  const double hy0 = hole_centre_m.y() - hole_half_y_m, hy1 = hole_centre_m.y() + hole_half_y_m;
  const double zb = hole_bottom_z_m;
  return {
      box(lo, V(hi.x(), hi.y(), zb)),                      // under the hole
      box(V(lo.x(), lo.y(), zb), V(hx0, hi.y(), hi.z())),  // -x wall, full width
      box(V(hx1, lo.y(), zb), V(hi.x(), hi.y(), hi.z())),  // +x wall, full width
      box(V(hx0, lo.y(), zb), V(hx1, hy0, hi.z())),        // -y wall, between the others
      box(V(hx0, hy1, zb), V(hx1, hi.y(), hi.z())),        // +y wall
  };
}

PegInHoleModels PegInHoleModels::load(const std::filesystem::path& models_dir) {
  PegInHoleModels m{
      contact::Polyhedron::load(models_dir / "peg.off"), contact::Polyhedron::load(models_dir / "block.off"), {}};
  m.geometry = PegInHoleGeometry::from_models(m.peg, m.block);
  return m;
}

double peg_penetration_m(const PegInHoleGeometry& geometry, const Eigen::Isometry3d& block_T_peg) {
  const V peg_half(geometry.peg_half_x_m, geometry.peg_half_y_m, geometry.peg_length_m / 2);
  const V peg_centre = block_T_peg * V(0, 0, geometry.peg_length_m / 2);
  const Eigen::Matrix3d peg_axes = block_T_peg.linear();
  double depth = 0;
  for (const auto& piece : geometry.block_pieces())
    depth = std::max(depth, box_penetration(peg_centre, peg_axes, peg_half, piece.centre_m, Eigen::Matrix3d::Identity(),
                                            piece.half_size_m));
  return depth;
}

}  // namespace mitori::world
