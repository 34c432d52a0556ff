#include "peg_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mitori/contact/solid.hpp"

namespace mitori::world {

namespace {

using V = Eigen::Vector3d;

using V2 = Eigen::Vector2d;

// Whether two boxes overlap, the second turned by `rotation` about its centre.
bool overlap(const V& a_centre, const V& a_half, const V& b_centre, const V& b_half, const Eigen::Matrix3d& rotation) {
  const V reach = a_half + rotation.cwiseAbs() * b_half;
  return ((b_centre - a_centre).cwiseAbs() - reach).maxCoeff() <= 0;
}

double segment_distance(const V2& a, const V2& b, const V2& p) {
  const V2 ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + s * ab - p).norm();
}

}  // namespace

Matrix6d point_spring(const V& r) {
  Eigen::Matrix3d cross;  // [r]x
  cross << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  Eigen::Matrix<double, 3, 6> j;
  j << Eigen::Matrix3d::Identity(), -cross;
  return j.transpose() * j;
}

std::vector<EdgeSample> convex_edge_samples(const contact::Polyhedron& model, double spacing_m) {
  std::vector<EdgeSample> out;
  std::vector<double> vertex_length(model.vertices.size(), 0.0);
  std::vector<std::vector<V>> vertex_normals(model.vertices.size());
  const auto add_normal = [](std::vector<V>& normals, const V& n) {
    for (const V& m : normals)
      if (m.dot(n) > 1.0 - 1e-9) return;
    normals.push_back(n);
  };
  for (const auto& e : model.edges) {
    if (e.kind != contact::EdgeKind::kConvex) continue;
    const auto a = static_cast<size_t>(e.a);
    const auto b = static_cast<size_t>(e.b);
    const std::vector<V> normals{model.faces[static_cast<size_t>(e.face_left)].normal,
                                 model.faces[static_cast<size_t>(e.face_right)].normal};
    const V along = model.vertices[b] - model.vertices[a];
    const int steps = std::max(1, static_cast<int>(std::ceil(along.norm() / spacing_m)));
    const double step_m = along.norm() / steps;
    for (int i = 1; i < steps; ++i)
      out.push_back({model.vertices[a] + along * (static_cast<double>(i) / steps), step_m, normals});
    for (const size_t v : {a, b}) {
      vertex_length[v] += step_m / 2;
      for (const V& n : normals) add_normal(vertex_normals[v], n);
    }
  }
  for (size_t v = 0; v < model.vertices.size(); ++v)
    if (vertex_length[v] > 0) out.push_back({model.vertices[v], vertex_length[v], vertex_normals[v]});
  return out;
}
PegPrism::PegPrism(const PairGeometry& g) : section_(g.peg_section_m), half_length_m_(g.peg_length_m / 2) {
  const size_t n = section_.size();
  for (size_t i = 0; i < n; ++i) {
    const V2 normal = parts::edge_normal(section_, i);
    const V2& a = section_[i];
    const V2& b = section_[(i + 1) % n];
    sides_.push_back({normal, normal.dot(a), a, b});
    const V2& c = section_[(i + 2) % n];
    if ((b - a).x() * (c - b).y() - (b - a).y() * (c - b).x() < 0) convex_ = false;
  }
  std::stable_sort(sides_.begin(), sides_.end(),
                   [](const Side& l, const Side& r) { return std::abs(l.normal.x()) > std::abs(r.normal.x()); });
}

std::optional<Penetration> PegPrism::edge_point_penetration(const V& p, const std::vector<V>& face_normals,
                                                            const Eigen::Matrix3d& peg_R_normals) const {
  // Along the axis as a box's half length, so that a box-shaped peg gives what a box test does.
  const double along = p.z() - half_length_m_;
  const double cap_room = half_length_m_ - std::abs(along);
  if (cap_room < 0) return std::nullopt;
  const V2 q = p.head<2>();
  if (!convex_ && !parts::inside_polygon(section_, q)) return std::nullopt;
  std::optional<Penetration> best, nearest;
  const auto consider = [&](double room, const V& normal) {
    if (!nearest || room < nearest->depth_m) nearest = Penetration{room, normal};
    // The point pushes the peg inward through this face: along -normal.
    const bool pushable = std::any_of(face_normals.begin(), face_normals.end(),
                                      [&](const V& n) { return (-normal).dot(peg_R_normals * n) >= 0.5; });
    if (pushable && (!best || room < best->depth_m)) best = Penetration{room, normal};
  };
  for (const Side& side : sides_) {
    const double room = convex_ ? side.offset_m - side.normal.dot(q) : segment_distance(side.a, side.b, q);
    if (room < 0) return std::nullopt;                // outside a convex section
    if (convex_ && side.normal.dot(q) < 0) continue;  // a face on the far side of the axis
    consider(room, V(side.normal.x(), side.normal.y(), 0.0));
  }
  consider(cap_room, V(0, 0, along >= 0 ? 1.0 : -1.0));
  return best ? best : nearest;
}

namespace {

// The real parts fit with a clearance. Where the CAD gives it as zero (the shipped square pair),
// the physics widens the hole by `c` on every side (each vertex of the walls and of the chamfer
// moves out with its edges), rather than letting the peg sink that far into every face. A peg
// resting on the top face then sits on it, not 0.1 mm into it; were it inside, the rim's edge
// would be inside the peg too, and as the peg's side came over the rim its nearest face would
// turn from the bottom to the side and hold it back. A clearance the CAD does give is the real
// one, and the hole is left as it is.
PegInHoleModels with_clearance(const PegInHoleModels& m, double c) {
  PegInHoleModels out = m;
  const PairGeometry& g = m.geometry;
  if (c <= 0 || g.clearance_m > 0) return out;
  constexpr double kOnVertex = 1e-9;
  const Eigen::Isometry3d hole_T_block = g.block_T_hole.inverse();
  const Eigen::Matrix2d block_R_hole = g.block_T_hole.linear().topLeftCorner<2, 2>();
  std::string off =
      "OFF\n" + std::to_string(m.block.vertices.size()) + " " + std::to_string(m.block.faces.size()) + " 0\n";
  char buf[96];
  for (V v : m.block.vertices) {
    // The hole's outline at the vertex's height, and where each of its vertices goes.
    const double widening = std::clamp(v.z() - g.wall_top_z_m(), 0.0, g.chamfer_m);
    const parts::Polygon2d at = widening > 0 ? parts::offset_polygon(g.hole_section_m, widening) : g.hole_section_m;
    const parts::Polygon2d moved = parts::offset_polygon(at, 1.0);
    const V2 q = (hole_T_block * v).head<2>();
    if (v.z() > g.hole_bottom_z_m - kOnVertex || g.hole_through)
      for (size_t i = 0; i < at.size(); ++i)
        if ((q - at[i]).norm() < kOnVertex) {
          v.head<2>() += c * (block_R_hole * (moved[i] - at[i]));
          break;
        }
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    off += buf;
  }
  for (const auto& f : m.block.faces) {
    off += std::to_string(f.vertices.size());
    for (const int i : f.vertices) off += " " + std::to_string(i);
    off += "\n";
  }
  out.block = contact::Polyhedron::parse_off(off, "the holed block with its hole widened by the clearance");
  out.geometry.hole_section_m = parts::offset_polygon(g.hole_section_m, c);
  out.geometry.clearance_m = c;
  out.geometry.hole_half_x_m += c;
  out.geometry.hole_half_y_m += c;
  return out;
}

}  // namespace

PegContacts::PegContacts(const PegInHoleModels& models, const Eigen::Isometry3d& world_T_block,
                         const ContactMaterial& material, double spacing_m)
    : PegContacts(with_clearance(models, material.clearance_m), world_T_block, material, spacing_m, Widened{}) {}

PegContacts::PegContacts(const PegInHoleModels& models, const Eigen::Isometry3d& world_T_block,
                         const ContactMaterial& material, double spacing_m, Widened)
    : material_(material),
      stiffness_per_length_n_m2_(material.stiffness_n_m / kContactReferenceLengthM),
      block_(models.block),
      geometry_(models.geometry),
      peg_(models.geometry),
      world_T_block_(world_T_block),
      peg_samples_(convex_edge_samples(models.peg, spacing_m)),
      block_samples_(convex_edge_samples(block_, spacing_m)) {
  const auto& g = models.geometry;
  block_box_ = {0.5 * (g.block_min_m + g.block_max_m), 0.5 * (g.block_max_m - g.block_min_m)};
  V2 lo = V2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  double radius2 = 0;
  for (const V2& s : g.peg_section_m) {
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
    radius2 = std::max(radius2, V(s.x(), s.y(), g.peg_length_m / 2).squaredNorm());
  }
  peg_box_ = {V(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), g.peg_length_m / 2),
              V(0.5 * (hi.x() - lo.x()), 0.5 * (hi.y() - lo.y()), g.peg_length_m / 2)};
  peg_radius2_m2_ = radius2;
  for (auto& s : block_samples_) {
    s.point_m = world_T_block * s.point_m;
    for (V& n : s.face_normals) n = world_T_block.linear() * n;
  }
  contacts_.reserve(peg_samples_.size() + block_samples_.size());
}

std::optional<Penetration> PegContacts::block_penetration(const V& p) const {
  if ((((p - block_box_.centre_m).cwiseAbs() - block_box_.half_size_m).array() > 0).any() || geometry_.in_hole(p))
    return std::nullopt;
  // A face is at least as far as its plane: start from the face with the nearest plane, and
  // look at another only when its plane is nearer than the best point found so far (which,
  // unless the point projects outside that face, none is).
  const auto plane_m = [&](const contact::Face& f) { return std::abs(f.normal.dot(p) - f.offset); };
  size_t nearest = 0;
  for (size_t f = 1; f < block_.faces.size(); ++f)
    if (plane_m(block_.faces[f]) < plane_m(block_.faces[nearest])) nearest = f;
  const double nearest_plane_m = plane_m(block_.faces[nearest]);
  size_t best_face = nearest;
  V best = contact::closest_point_on_face(block_, nearest, p);
  double depth = (best - p).norm();
  for (size_t f = 0; f < block_.faces.size() && depth > nearest_plane_m; ++f) {
    if (f == nearest || plane_m(block_.faces[f]) >= depth) continue;
    const V q = contact::closest_point_on_face(block_, f, p);
    if ((q - p).norm() < depth) {
      best = q;
      best_face = f;
      depth = (q - p).norm();
    }
  }
  // Towards the closest point, which near a concave edge (the hole's bottom) is neither face's
  // normal; on the surface itself, the face's.
  return Penetration{depth, depth > 0 ? V((best - p) / depth) : block_.faces[best_face].normal};
}

void PegContacts::update(const Eigen::Isometry3d& world_T_peg, const V& centre_world, const Vector6d& velocity) {
  centre_world_ = centre_world;
  velocity_ = velocity;
  wrench_.setZero();
  stiffness_.setZero();
  damping_.setZero();
  max_depth_m_ = 0;
  contacts_.clear();

  const Eigen::Matrix3d world_R_peg = world_T_peg.linear();
  const Eigen::Isometry3d block_T_peg = world_T_block_.inverse() * world_T_peg;
  const double table_reach_m = (world_R_peg.cwiseAbs() * peg_box_.half_size_m).z();
  const bool near_table = (world_T_peg * peg_box_.centre_m).z() < table_reach_m;
  const bool near_block = overlap(block_box_.centre_m, block_box_.half_size_m, block_T_peg * peg_box_.centre_m,
                                  peg_box_.half_size_m, block_T_peg.linear());

  if (near_table || near_block) {
    for (const auto& s : peg_samples_) {
      const V p = world_T_peg * s.point_m;
      if (p.z() < 0) push(p, V::UnitZ(), -p.z(), s.length_m, ContactSource::kPegOnTable);
      if (!near_block) continue;
      if (const auto in = block_penetration(block_T_peg * s.point_m))
        push(p, world_T_block_.linear() * in->normal, in->depth_m, s.length_m, ContactSource::kPegInBlock);
    }
  }
  if (!near_block) return;
  const Eigen::Isometry3d peg_T_world = world_T_peg.inverse();
  const double peg_radius2 = peg_radius2_m2_;
  for (const auto& s : block_samples_) {
    if ((s.point_m - centre_world).squaredNorm() > peg_radius2) continue;
    if (const auto in = peg_.edge_point_penetration(peg_T_world * s.point_m, s.face_normals, peg_T_world.linear()))
      push(s.point_m, -(world_R_peg * in->normal), in->depth_m, s.length_m, ContactSource::kBlockInPeg);
  }
}

void PegContacts::push(const V& point, const V& normal, double depth_m, double length_m, ContactSource source) {
  max_depth_m_ = std::max(max_depth_m_, depth_m);
  if (depth_m <= 0) return;
  const double k = stiffness_per_length_n_m2_ * length_m;
  const double c = k * material_.damping_s;
  const V r = point - centre_world_;
  const V v = velocity_.head<3>() + velocity_.tail<3>().cross(r);
  const double separating_m_s = normal.dot(v);
  const double normal_n = k * depth_m - c * separating_m_s;
  if (normal_n <= 0) return;  // separating faster than the spring pushes: no pull
  const V slip = v - separating_m_s * normal;
  const double friction_n_s_m = material_.friction * normal_n / std::max(slip.norm(), material_.slip_speed_m_s);
  const V force = normal_n * normal - friction_n_s_m * slip;
  wrench_.head<3>() += force;
  wrench_.tail<3>() += r.cross(force);

  // The point's velocity along the normal is (n, r x n) . (v, w).
  Vector6d jn;
  jn << normal, r.cross(normal);
  const Matrix6d normal_outer = jn * jn.transpose();
  stiffness_.noalias() -= k * normal_outer;
  damping_.noalias() -= c * normal_outer + friction_n_s_m * (point_spring(r) - normal_outer);
  contacts_.push_back({point, normal, force, depth_m, source});
}

}  // namespace mitori::world
