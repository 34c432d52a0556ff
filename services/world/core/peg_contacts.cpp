#include "peg_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mitori/contact/solid.hpp"

namespace mitori::world {

namespace {

using V = Eigen::Vector3d;

bool contains(const AlignedBox& box, const V& p) {
  return ((p - box.centre_m).cwiseAbs() - box.half_size_m).maxCoeff() <= 0;
}

// Whether two boxes overlap, the second turned by `rotation` about its centre.
bool overlap(const AlignedBox& a, const AlignedBox& b, const Eigen::Matrix3d& rotation) {
  const V reach = a.half_size_m + rotation.cwiseAbs() * b.half_size_m;
  return ((b.centre_m - a.centre_m).cwiseAbs() - reach).maxCoeff() <= 0;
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
std::optional<Penetration> box_penetration(const AlignedBox& box, const V& p) {
  const V offset = p - box.centre_m;
  const V room = box.half_size_m - offset.cwiseAbs();  // to the nearer face, per axis
  Eigen::Index axis = 0;
  const double depth = room.minCoeff(&axis);
  if (depth < 0) return std::nullopt;
  V normal = V::Zero();
  normal(axis) = offset(axis) >= 0 ? 1.0 : -1.0;
  return Penetration{depth, normal};
}

std::optional<Penetration> edge_point_penetration(const AlignedBox& box, const V& p, const std::vector<V>& face_normals,
                                                  const Eigen::Matrix3d& box_R_normals) {
  const auto nearest = box_penetration(box, p);
  if (!nearest) return std::nullopt;
  const V offset = p - box.centre_m;
  const V room = box.half_size_m - offset.cwiseAbs();
  std::optional<Penetration> best;
  for (Eigen::Index axis = 0; axis < 3; ++axis) {
    V normal = V::Zero();
    normal(axis) = offset(axis) >= 0 ? 1.0 : -1.0;
    // The point pushes the box inward through this face: along -normal.
    const bool pushable = std::any_of(face_normals.begin(), face_normals.end(),
                                      [&](const V& n) { return (-normal).dot(box_R_normals * n) >= 0.5; });
    if (pushable && (!best || room(axis) < best->depth_m)) best = Penetration{room(axis), normal};
  }
  return best ? best : nearest;
}

namespace {

// The real parts fit with a clearance that the CAD gives as zero: the physics widens the hole by
// it on every side (each vertex on a wall's plane moves out), rather than letting the peg sink
// that far into every face. A peg resting on the top face then sits on it, not 0.1 mm into it;
// were it inside, the rim's edge would be inside the peg too, and as the peg's side came over
// the rim its nearest face would turn from the bottom to the side and hold it back.
PegInHoleModels with_clearance(const PegInHoleModels& m, double c) {
  PegInHoleModels out = m;
  if (c <= 0) return out;
  const PegInHoleGeometry& g = m.geometry;
  constexpr double kOnPlane = 1e-9;
  std::string off =
      "OFF\n" + std::to_string(m.block.vertices.size()) + " " + std::to_string(m.block.faces.size()) + " 0\n";
  char buf[96];
  for (V v : m.block.vertices) {
    const double dx = v.x() - g.hole_centre_m.x(), dy = v.y() - g.hole_centre_m.y();
    if (std::abs(std::abs(dx) - g.hole_half_x_m) < kOnPlane) v.x() += std::copysign(c, dx);
    if (std::abs(std::abs(dy) - g.hole_half_y_m) < kOnPlane) v.y() += std::copysign(c, dy);
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    off += buf;
  }
  for (const auto& f : m.block.faces) {
    off += std::to_string(f.vertices.size());
    for (const int i : f.vertices) off += " " + std::to_string(i);
    off += "\n";
  }
  out.block = contact::Polyhedron::parse_off(off, "the holed block with its hole widened by the clearance");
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
      block_pieces_(models.geometry.block_pieces()),
      world_T_block_(world_T_block),
      peg_samples_(convex_edge_samples(models.peg, spacing_m)),
      block_samples_(convex_edge_samples(block_, spacing_m)) {
  const auto& g = models.geometry;
  block_box_ = {0.5 * (g.block_min_m + g.block_max_m), 0.5 * (g.block_max_m - g.block_min_m)};
  peg_box_ = {V(0, 0, g.peg_length_m / 2), V(g.peg_half_x_m, g.peg_half_y_m, g.peg_length_m / 2)};
  for (auto& s : block_samples_) {
    s.point_m = world_T_block * s.point_m;
    for (V& n : s.face_normals) n = world_T_block.linear() * n;
  }
  contacts_.reserve(peg_samples_.size() + block_samples_.size());
}

std::optional<Penetration> PegContacts::block_penetration(const V& p) const {
  if (std::none_of(block_pieces_.begin(), block_pieces_.end(), [&](const AlignedBox& b) { return contains(b, p); }))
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
  const bool near_block =
      overlap(block_box_, {block_T_peg * peg_box_.centre_m, peg_box_.half_size_m}, block_T_peg.linear());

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
  const double peg_radius2 = peg_box_.half_size_m.squaredNorm();
  for (const auto& s : block_samples_) {
    if ((s.point_m - centre_world).squaredNorm() > peg_radius2) continue;
    if (const auto in = edge_point_penetration(peg_box_, peg_T_world * s.point_m, s.face_normals, peg_T_world.linear()))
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
