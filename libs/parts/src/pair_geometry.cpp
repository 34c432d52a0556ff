#include "mitori/parts/pair_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "geometry2d.hpp"

namespace mitori::parts {

namespace {

using V = Eigen::Vector3d;
using V2 = Eigen::Vector2d;

constexpr double kLengthEps = 1e-9;  // m: model coordinates are given to the micrometre or better
constexpr double kShapeEps = 1e-6;   // m: how far a matched vertex may be from the peg's offset
constexpr double kAngleEps = 1e-6;   // rad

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

V2 rotate(double yaw, const V2& p) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}
double wrap(double a) {  // to (-pi, pi]
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

double segment_distance(const V2& a, const V2& b, const V2& p) {
  const V2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

// Drops vertices that lie on the line through their neighbours.
Polygon2d without_collinear(Polygon2d poly) {
  for (bool changed = true; changed && poly.size() > 3;) {
    changed = false;
    for (size_t i = 0; i < poly.size(); ++i) {
      const V2& a = poly[(i + poly.size() - 1) % poly.size()];
      const V2& b = poly[i];
      const V2& c = poly[(i + 1) % poly.size()];
      if (std::abs(cross(b - a, c - b)) <= kLengthEps * ((b - a).norm() + (c - b).norm()) ||
          (b - a).norm() < kLengthEps) {
        poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return poly;
}

// The section, at height z, of the model's vertical faces that span it, as one counter-clockwise
// loop. `solid_outside`: the faces bound a hole (their normals point into it, away from the
// material), so the loop is that of the empty region. Empty when the faces do not close one loop.
std::optional<Polygon2d> vertical_section(const contact::Polyhedron& model, const std::vector<size_t>& faces, double z,
                                          bool solid_outside) {
  struct Segment {
    V2 a, b;
  };
  std::vector<Segment> segments;
  for (const size_t f : faces) {
    const auto& face = model.faces[f];
    std::vector<V2> cut;
    const size_t n = face.vertices.size();
    for (size_t i = 0; i < n; ++i) {
      const V& p = model.vertices[static_cast<size_t>(face.vertices[i])];
      const V& q = model.vertices[static_cast<size_t>(face.vertices[(i + 1) % n])];
      if ((p.z() - z) * (q.z() - z) < 0) cut.push_back((p + (z - p.z()) / (q.z() - p.z()) * (q - p)).head<2>());
    }
    if (cut.size() != 2) continue;
    // Counter-clockwise around the region: along z x (the region's outward normal).
    const V2 outward = solid_outside ? V2(-face.normal.head<2>()) : V2(face.normal.head<2>());
    const V2 along(-outward.y(), outward.x());
    if ((cut[1] - cut[0]).dot(along) < 0) std::swap(cut[0], cut[1]);
    segments.push_back({cut[0], cut[1]});
  }
  if (segments.size() < 3) return std::nullopt;
  Polygon2d loop{segments.front().a};
  V2 end = segments.front().b;
  std::vector<bool> used(segments.size(), false);
  used[0] = true;
  for (size_t k = 1; k < segments.size(); ++k) {
    size_t next = segments.size();
    for (size_t i = 0; i < segments.size(); ++i)
      if (!used[i] && (segments[i].a - end).norm() < kShapeEps) next = i;
    if (next == segments.size()) return std::nullopt;
    used[next] = true;
    loop.push_back(segments[next].a);
    end = segments[next].b;
  }
  if ((end - loop.front()).norm() >= kShapeEps) return std::nullopt;  // not one closed loop
  loop = without_collinear(loop);
  if (loop.size() < 3 || polygon_area(loop) <= 0) return std::nullopt;
  return loop;
}

// The minimum distance between two polygons' boundaries that do not cross.
double polygon_gap(const Polygon2d& a, const Polygon2d& b) {
  double d = std::numeric_limits<double>::infinity();
  for (const V2& p : a) d = std::min(d, boundary_distance(b, p));
  for (const V2& p : b) d = std::min(d, boundary_distance(a, p));
  return d;
}

// How far the peg may stand from a wall: the translations t the walls allow are those with
// n_i . t <= gap_i for every edge i of the peg's section (its outward normal n_i, its wall gap_i
// away when centred), a polygon; the largest gap_i - n_i . t over it lies at one of its corners,
// where two of the constraints meet. (For a section that is not convex the half-planes bound
// the translations a little too generously: the play errs large, never small.)
double fit_play(const Polygon2d& peg, const Polygon2d& hole) {
  const size_t n = peg.size();
  std::vector<V2> normals(n);
  std::vector<double> gaps(n);
  for (size_t i = 0; i < n; ++i) {
    normals[i] = edge_normal(peg, i);
    gaps[i] = normals[i].dot(hole[i] - peg[i]);
  }
  double play = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      Eigen::Matrix2d a;
      a << normals[i].transpose(), normals[j].transpose();
      if (std::abs(a.determinant()) < 1e-9) continue;  // parallel walls meet nowhere
      const V2 t = a.inverse() * V2(gaps[i], gaps[j]);
      bool allowed = true;
      for (size_t k = 0; k < n && allowed; ++k) allowed = normals[k].dot(t) <= gaps[k] + kLengthEps;
      if (!allowed) continue;
      for (size_t k = 0; k < n; ++k) play = std::max(play, gaps[k] - normals[k].dot(t));
    }
  return play;
}

// The peg's section matched onto the hole's: a turn, a shift, a clearance.
struct Match {
  double yaw = 0;
  V2 shift = V2::Zero();
  double clearance = 0;
  size_t first = 0;  // the hole vertex matching the peg's vertex 0
  double error = 0;  // the largest vertex residual
};

// For every vertex correspondence under which the sections' edges are parallel, the least-squares
// shift and clearance of `hole` = turned `peg` offset outward (mitred) and shifted.
std::vector<Match> matches(const Polygon2d& peg, const Polygon2d& hole) {
  std::vector<Match> out;
  const size_t n = peg.size();
  if (hole.size() != n) return out;
  for (size_t k = 0; k < n; ++k) {
    const auto angle = [](const Polygon2d& p, size_t i) {
      const V2 d = p[(i + 1) % p.size()] - p[i];
      return std::atan2(d.y(), d.x());
    };
    const double yaw = wrap(angle(hole, k) - angle(peg, 0));
    bool parallel = true;
    for (size_t i = 0; i < n && parallel; ++i)
      parallel = std::abs(wrap(angle(hole, (i + k) % n) - angle(peg, i) - yaw)) < kAngleEps;
    if (!parallel) continue;
    // hole[i + k] = R peg[i] + shift + clearance * miter_i: linear least squares in 3 unknowns.
    Polygon2d turned(n);
    for (size_t i = 0; i < n; ++i) turned[i] = yaw == 0 ? peg[i] : rotate(yaw, peg[i]);
    const Polygon2d unit = offset_polygon(turned, 1.0);
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < n; ++i) {
      const V2 miter = unit[i] - turned[i];
      const V2 rhs = hole[(i + k) % n] - turned[i];
      for (int r = 0; r < 2; ++r) {
        const Eigen::Vector3d row(r == 0 ? 1.0 : 0.0, r == 1 ? 1.0 : 0.0, miter(r));
        ata += row * row.transpose();
        atb += row * rhs(r);
      }
    }
    const Eigen::Vector3d x = ata.ldlt().solve(atb);
    Match m{yaw, x.head<2>(), x.z(), k, 0};
    if (std::abs(m.clearance) < kLengthEps) {
      // A zero-clearance fit (the shipped pair's): exactly zero, the shift the mean residual.
      m.clearance = 0;
      m.shift.setZero();
      for (size_t i = 0; i < n; ++i) m.shift += hole[(i + k) % n] - turned[i];
      m.shift /= static_cast<double>(n);
    }
    for (size_t i = 0; i < n; ++i) {
      const V2 miter = unit[i] - turned[i];
      m.error = std::max(m.error, (hole[(i + k) % n] - turned[i] - m.shift - m.clearance * miter).norm());
    }
    out.push_back(m);
  }
  return out;
}

// The volume of the hole the geometry describes: the walls' prism and the chamfer's frustum
// (its section's area is quadratic in the height, so Simpson's rule is exact).
double hole_volume(const PairGeometry& g) {
  const double walls = polygon_area(g.hole_section_m) * (g.wall_top_z_m() - g.hole_bottom_z_m);
  if (g.chamfer_m <= 0) return walls;
  const double a0 = polygon_area(g.hole_section_m);
  const double a1 = polygon_area(offset_polygon(g.hole_section_m, g.chamfer_m / 2));
  const double a2 = polygon_area(offset_polygon(g.hole_section_m, g.chamfer_m));
  return walls + g.chamfer_m * (a0 + 4 * a1 + a2) / 6;
}

}  // namespace

V2 edge_normal(const Polygon2d& polygon, size_t i) { return outward_normal(polygon, i); }

double polygon_area(const Polygon2d& polygon) { return signed_area(polygon); }

V2 polygon_centroid(const Polygon2d& polygon) { return area_centroid(polygon); }

bool inside_polygon(const Polygon2d& polygon, const V2& p) {
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const V2& a = polygon[i];
    const V2& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return inside;
}

double boundary_distance(const Polygon2d& polygon, const V2& p) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon.size(); ++i)
    d = std::min(d, segment_distance(polygon[i], polygon[(i + 1) % polygon.size()], p));
  return d;
}

Polygon2d offset_polygon(const Polygon2d& polygon, double distance_m) { return mitred_offset(polygon, distance_m); }

Polygon2d PairGeometry::mouth_section_m() const {
  return chamfer_m > 0 ? offset_polygon(hole_section_m, chamfer_m) : hole_section_m;
}

PairGeometry PairGeometry::from_models(const contact::Polyhedron& peg, const contact::Polyhedron& block) {
  PairGeometry g;

  // ---- the peg: a prism standing on z = 0 ----
  V lo, hi;
  bounds(peg, &lo, &hi);
  if (std::abs(lo.z()) > kLengthEps) fail(peg, "the peg's bottom must be at z = 0 (it is at z = " + mm(lo.z()) + ")");
  g.peg_length_m = hi.z() - lo.z();
  for (const V& v : peg.vertices)
    if (std::abs(v.z()) > kLengthEps && std::abs(v.z() - g.peg_length_m) > kLengthEps)
      fail(peg, "the peg must be a prism along z: a vertex at z = " + mm(v.z()) + " is on neither cap (z = 0 or " +
                    mm(g.peg_length_m) + ")");
  std::vector<size_t> sides;
  for (size_t f = 0; f < peg.faces.size(); ++f) {
    const double nz = peg.faces[f].normal.z();
    if (std::abs(nz) < kAngleEps)
      sides.push_back(f);
    else if (std::abs(std::abs(nz) - 1) > kAngleEps)
      fail(peg, "the peg must be a prism along z: a face is sloped");
  }
  const auto section = vertical_section(peg, sides, g.peg_length_m / 2, false);
  if (!section) fail(peg, "the peg must be a prism along z: its sides do not close one section");
  g.peg_section_m = *section;
  // Both caps the same polygon: each cap's vertices on the section's boundary, and every section
  // vertex on both caps.
  for (const V& v : peg.vertices)
    if (boundary_distance(g.peg_section_m, v.head<2>()) > kShapeEps)
      fail(peg, "the peg's caps are not its section: a vertex at (" + mm(v.x()) + ", " + mm(v.y()) + ", " + mm(v.z()) +
                    ") is off its sides");
  for (const V2& s : g.peg_section_m)
    for (const double z : {0.0, g.peg_length_m})
      if (std::none_of(peg.vertices.begin(), peg.vertices.end(),
                       [&](const V& v) { return (v - V(s.x(), s.y(), z)).norm() < kShapeEps; }))
        fail(peg, "the peg's caps are not the same polygon: no vertex at (" + mm(s.x()) + ", " + mm(s.y()) + ", " +
                      mm(z) + ")");
  const double area = polygon_area(g.peg_section_m);
  if (std::abs(peg.volume() - area * g.peg_length_m) > 1e-9 * area * g.peg_length_m)
    fail(peg, "the peg must be a prism (its volume is not its section's area times its length)");
  const V2 centroid = polygon_centroid(g.peg_section_m);
  if (centroid.norm() > kShapeEps)
    fail(peg, "the peg's origin must be its section's area centroid (it is at (" + mm(centroid.x()) + ", " +
                  mm(centroid.y()) + "))");
  g.peg_half_x_m = (hi.x() - lo.x()) / 2;
  g.peg_half_y_m = (hi.y() - lo.y()) / 2;

  // ---- the block: a box, and the faces that are not on it make the hole ----
  bounds(block, &g.block_min_m, &g.block_max_m);
  const double top = g.block_max_m.z();
  const auto on_box = [&](const contact::Face& f) {
    for (int axis = 0; axis < 3; ++axis)
      for (const double plane : {g.block_min_m(axis), g.block_max_m(axis)})
        if (std::abs(std::abs(f.normal(axis)) - 1) < kAngleEps &&
            std::all_of(f.vertices.begin(), f.vertices.end(), [&](int i) {
              return std::abs(block.vertices[static_cast<size_t>(i)](axis) - plane) < kLengthEps;
            }))
          return true;
    return false;
  };
  std::vector<size_t> walls;
  bool sloped = false, bottom = false;
  double wall_top = -std::numeric_limits<double>::infinity(), wall_bottom = -wall_top;
  for (size_t f = 0; f < block.faces.size(); ++f) {
    const auto& face = block.faces[f];
    if (on_box(face)) continue;
    const double nz = face.normal.z();
    if (std::abs(nz) < kAngleEps) {
      walls.push_back(f);
      for (const int i : face.vertices) {
        wall_top = std::max(wall_top, block.vertices[static_cast<size_t>(i)].z());
        wall_bottom = std::min(wall_bottom, block.vertices[static_cast<size_t>(i)].z());
      }
    } else if (nz > 1 - kAngleEps) {
      bottom = true;
    } else if (std::abs(nz - std::sqrt(0.5)) < kAngleEps) {
      sloped = true;
    } else {
      fail(block,
           "a face inside the block is neither a wall, a level bottom nor a 45-degree chamfer (its normal's z is " +
               std::to_string(nz) + ")");
    }
  }
  if (walls.empty()) fail(block, "no hole: no face inside the block's box is a wall");
  for (const size_t f : walls)
    for (const int i : block.faces[f].vertices) {
      const double z = block.vertices[static_cast<size_t>(i)].z();
      if (std::abs(z - wall_top) > kLengthEps && std::abs(z - wall_bottom) > kLengthEps)
        fail(block, "the hole's walls must be a prism: a wall vertex at z = " + mm(z) + " is neither at their top (" +
                        mm(wall_top) + ") nor at their bottom (" + mm(wall_bottom) + ")");
    }
  g.hole_through = std::abs(wall_bottom - g.block_min_m.z()) < kLengthEps;
  if (!g.hole_through && !bottom) fail(block, "the hole has neither a level bottom nor a way through the block");
  g.hole_bottom_z_m = g.hole_through ? g.block_min_m.z() : wall_bottom;
  g.chamfer_m = top - wall_top;
  if (g.chamfer_m < kLengthEps) g.chamfer_m = 0;
  if ((g.chamfer_m > 0) != sloped)
    fail(block, g.chamfer_m > 0 ? "the hole's walls end " + mm(g.chamfer_m) + " below the top face without a chamfer"
                                : "a chamfer's face, but the walls reach the top face");
  const auto walls_section = vertical_section(block, walls, 0.5 * (wall_top + wall_bottom), true);
  if (!walls_section) fail(block, "the hole's walls do not close one section");

  // ---- the hole's frame: the peg's section matched onto the walls' ----
  const auto found = matches(g.peg_section_m, *walls_section);
  const Match* best = nullptr;
  for (const auto& m : found)
    if (m.error < kShapeEps && (!best || std::abs(m.yaw) < std::abs(best->yaw) - kAngleEps ||
                                (std::abs(m.yaw) < std::abs(best->yaw) + kAngleEps && m.yaw < best->yaw)))
      best = &m;
  if (!best) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& m : found) nearest = std::min(nearest, m.error);
    fail(peg, "the peg (a " + std::to_string(g.peg_section_m.size()) + "-gon) does not fit the hole (a " +
                  std::to_string(walls_section->size()) + "-gon): the hole's section is not the peg's offset outward" +
                  (found.empty() ? std::string(" (no turn makes their edges parallel)")
                                 : " (the best match is " + mm(nearest) + " off)"));
  }
  if (best->clearance < 0)
    fail(peg, "the peg does not fit the hole: it is " + mm(-best->clearance) + " wider on every side");
  g.hole_yaw_rad = best->yaw;
  g.hole_centre_m = best->shift;
  g.block_T_hole = Eigen::Isometry3d::Identity();
  g.block_T_hole.linear() = Eigen::AngleAxisd(g.hole_yaw_rad, V::UnitZ()).toRotationMatrix();
  g.block_T_hole.translation() = V(g.hole_centre_m.x(), g.hole_centre_m.y(), top);
  const size_t n = g.peg_section_m.size();
  g.hole_section_m.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const V2 d = (*walls_section)[(i + best->first) % n] - g.hole_centre_m;
    g.hole_section_m[i] = g.hole_yaw_rad == 0 ? d : rotate(-g.hole_yaw_rad, d);
  }
  g.clearance_m = best->clearance == 0 ? 0.0 : polygon_gap(g.peg_section_m, g.hole_section_m);
  g.play_m = best->clearance == 0 ? 0.0 : fit_play(g.peg_section_m, g.hole_section_m);
  V2 hole_lo = V2::Constant(std::numeric_limits<double>::infinity()), hole_hi = -hole_lo;
  for (const V2& p : g.hole_section_m) {
    hole_lo = hole_lo.cwiseMin(p);
    hole_hi = hole_hi.cwiseMax(p);
  }
  g.hole_half_x_m = (hole_hi.x() - hole_lo.x()) / 2;
  g.hole_half_y_m = (hole_hi.y() - hole_lo.y()) / 2;

  // ---- what else must hold ----
  for (const V2& p : g.mouth_section_m()) {
    const V2 b = g.hole_centre_m + (g.hole_yaw_rad == 0 ? p : rotate(g.hole_yaw_rad, p));
    if (b.x() <= g.block_min_m.x() || b.x() >= g.block_max_m.x() || b.y() <= g.block_min_m.y() ||
        b.y() >= g.block_max_m.y())
      fail(block, "the hole must lie inside the block's top face");
  }
  if (!g.hole_through && g.hole_bottom_z_m <= g.block_min_m.z()) fail(block, "the hole must lie inside the block");
  const V outer = g.block_max_m - g.block_min_m;
  if (std::abs(block.volume() - (outer.prod() - hole_volume(g))) > 1e-9 * outer.prod())
    fail(block, "the block must be a box with one prism hole (its volume is not the box's less the hole's)");
  if (g.peg_length_m <= g.hole_depth_m())
    fail(peg,
         "the peg (" + mm(g.peg_length_m) + ") must be longer than the hole is deep (" + mm(g.hole_depth_m()) + ")");
  return g;
}

bool PairGeometry::in_hole(const V& p) const {
  if (!hole_through && p.z() <= hole_bottom_z_m) return false;
  const V q = block_T_hole.inverse() * p;
  const double widening = p.z() - wall_top_z_m();
  if (widening <= 0 || chamfer_m <= 0) return inside_polygon(hole_section_m, q.head<2>());
  return inside_polygon(offset_polygon(hole_section_m, std::min(widening, chamfer_m)), q.head<2>());
}

double PairGeometry::block_depth_m(const V& p) const {
  if (((p - block_min_m).array() < 0).any() || ((block_max_m - p).array() < 0).any() || in_hole(p)) return 0;
  // To the outer box's faces...
  double depth = std::min((p - block_min_m).minCoeff(), (block_max_m - p).minCoeff());
  // ... or into the hole: the walls' prism (the distance to a product of sets is the root sum
  // of squares of the distances to each), then the chamfer's slope.
  const V q = block_T_hole.inverse() * p;
  const double z = p.z();
  const double dxy = inside_polygon(hole_section_m, q.head<2>()) ? 0.0 : boundary_distance(hole_section_m, q.head<2>());
  const double dz = hole_through ? 0.0 : std::max(0.0, hole_bottom_z_m - z);
  depth = std::min(depth, std::hypot(dxy, dz));
  if (chamfer_m > 0 && dxy > 0) {
    // Under the slope: across it, at 45 degrees, where the way out meets it (exact beside an
    // edge of the section, an approximation at its corners).
    const double rise = z - wall_top_z_m();
    const double foot = 0.5 * (rise + dxy);  // the height of the way out's end above the walls' top
    if (foot >= 0 && foot <= chamfer_m) depth = std::min(depth, std::max(0.0, dxy - rise) / std::sqrt(2.0));
  }
  return depth;
}

double PairGeometry::peg_depth_m(const V& p) const {
  if (p.z() < 0 || p.z() > peg_length_m || !inside_polygon(peg_section_m, p.head<2>())) return 0;
  return std::min({p.z(), peg_length_m - p.z(), boundary_distance(peg_section_m, p.head<2>())});
}

double fit_play_m(const contact::Polyhedron& peg, const contact::Polyhedron& block) {
  try {
    return PairGeometry::from_models(peg, block).play_m;
  } catch (const contact::ModelError&) {
    return 0;
  }
}

}  // namespace mitori::parts
