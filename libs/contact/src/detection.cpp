#include "mitori/contact/detection.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace mitori::contact {

namespace {

using V = Eigen::Vector3d;

struct WorldModel {
  const Polyhedron& model;
  std::vector<V> vertices;
  std::vector<V> normals;
  std::vector<double> offsets;

  WorldModel(const Polyhedron& m, const Eigen::Isometry3d& pose) : model(m) {
    for (const auto& v : m.vertices) vertices.push_back(pose * v);
    for (const auto& f : m.faces) {
      const V n = pose.linear() * f.normal;
      normals.push_back(n);
      offsets.push_back(n.dot(pose * m.vertices[static_cast<size_t>(f.vertices[0])]));
    }
  }
};

// Is x (on or near the plane of face f) inside the face polygon, allowing `margin`?
bool inside_face(const WorldModel& w, int f, const V& x, double margin) {
  const auto& idx = w.model.faces[static_cast<size_t>(f)].vertices;
  const V& n = w.normals[static_cast<size_t>(f)];
  for (size_t i = 0; i < idx.size(); ++i) {
    const V& a = w.vertices[static_cast<size_t>(idx[i])];
    const V& b = w.vertices[static_cast<size_t>(idx[(i + 1) % idx.size()])];
    const V inward = n.cross(b - a).normalized();  // counter-clockwise polygon: n x edge points in
    if (inward.dot(x - a) < -margin) return false;
  }
  return true;
}

// Distance from x to segment ab and the segment parameter of the closest point.
double segment_distance(const V& x, const V& a, const V& b, double* t) {
  const V d = b - a;
  const double s = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  if (t != nullptr) *t = s;
  return (a + s * d - x).norm();
}

ContactElement make(ContactType type, const V& p, const V& n) {
  ContactElement e;
  e.type = type;
  e.point = p;
  e.normal = n.normalized();
  return e;
}

class Detector {
 public:
  Detector(const WorldModel& g, const WorldModel& e, double tol) : g_(g), e_(e), tol_(tol) {}

  ContactRelation run() {
    vertices_against(g_, e_, true);
    vertices_against(e_, g_, false);
    edges();
    return std::move(out_);
  }

 private:
  void add(ContactType type, const V& p, const V& n, int gf, int ef, int group) {
    // A vertex on the flat seam of a split face meets both pieces: one element.
    for (const auto& c : out_.contacts)
      if (c.element.type == type && c.grasped_feature == gf && c.environment_feature == ef) return;
    out_.contacts.push_back({make(type, p, n), gf, ef, group});
  }

  // The vertices of `a` against the faces, edges and vertices of `b`. `a_is_grasped` picks
  // vertex-face (a = grasped) or face-vertex (a = environment) elements.
  void vertices_against(const WorldModel& a, const WorldModel& b, bool a_is_grasped) {
    const ContactType type = a_is_grasped ? ContactType::kVertexFace : ContactType::kFaceVertex;
    for (size_t vi = 0; vi < a.vertices.size(); ++vi) {
      const V& v = a.vertices[vi];
      const int va = static_cast<int>(vi);
      const bool v_convex = a.model.convex_vertex[vi];
      // Face features are reported as their patch (coplanar pieces count as one face).
      auto feature = [&](int bf) {
        const int patch = b.model.face_patch[static_cast<size_t>(bf)];
        return a_is_grasped ? std::pair{va, patch} : std::pair{patch, va};
      };
      // Vertex on vertex: the elements of the vertex against every face around the other.
      // Both convex: a singular contact (2.16). A concave grasped vertex on a convex
      // environment vertex is written from the other side (face-vertex), in the second pass.
      bool done = false;
      for (size_t wi = 0; wi < b.vertices.size() && !done; ++wi) {
        if ((b.vertices[wi] - v).norm() > tol_) continue;
        done = true;
        const int env_vertex = a_is_grasped ? static_cast<int>(wi) : va;
        const bool w_convex = b.model.convex_vertex[wi];
        if (a_is_grasped && !v_convex && w_convex) continue;
        if (!a_is_grasped && environment_vertices_done_.contains(env_vertex)) continue;
        environment_vertices_done_.insert(env_vertex);
        const bool singular = v_convex && w_convex;
        const int group = singular ? next_group_++ : -1;
        // In a corner (no convex edge at w) every face around it holds the vertex; at a
        // saddle (a hole's rim corner) only the faces the vertex's solid lies against.
        const bool saddle = !singular && has_convex_edge(b, static_cast<int>(wi));
        for (int f : b.model.vertex_faces[wi]) {
          if (saddle && !adjacent(a, b, f, v, V::Zero())) continue;
          const auto [gf, ef] = feature(f);
          add(type, v, b.normals[static_cast<size_t>(f)], gf, ef, group);
        }
      }
      if (done) continue;
      // Vertex on the inside of an edge: against both faces of the edge.
      for (size_t ei = 0; ei < b.model.edges.size() && !done; ++ei) {
        const auto& edge = b.model.edges[ei];
        if (edge.kind == EdgeKind::kFlat) continue;
        double t = 0;
        const V& p0 = b.vertices[static_cast<size_t>(edge.a)];
        const V& p1 = b.vertices[static_cast<size_t>(edge.b)];
        if (segment_distance(v, p0, p1, &t) > tol_) continue;
        if ((v - p0).norm() <= tol_ || (v - p1).norm() <= tol_) continue;  // at an end: a vertex case
        done = true;
        const bool singular = v_convex && edge.kind == EdgeKind::kConvex;
        const int group = singular ? next_group_++ : -1;
        for (int f : {edge.face_left, edge.face_right}) {
          // A vertex that is not convex touches only the faces its solid lies against.
          if (!singular && edge.kind == EdgeKind::kConvex && !adjacent(a, b, f, v, (p1 - p0).normalized())) continue;
          const auto [gf, ef] = feature(f);
          add(type, v, b.normals[static_cast<size_t>(f)], gf, ef, group);
        }
      }
      if (done) continue;
      // Vertex on a face.
      for (size_t fi = 0; fi < b.model.faces.size(); ++fi) {
        const double dist = b.normals[fi].dot(v) - b.offsets[fi];
        if (std::abs(dist) > tol_ || !inside_face(b, static_cast<int>(fi), v, tol_)) continue;
        const auto [gf, ef] = feature(static_cast<int>(fi));
        add(type, v, b.normals[fi], gf, ef, -1);
      }
    }
  }

  // Is the solid of `owner` (the vertex's model) adjacent to face f of `other` near x: do
  // points just outside f, a little way into f from the edge (or vertex) at x, lie inside
  // `owner`? Three directions within the face are tried, so a contact that covers only part of
  // the face's corner is still found.
  bool adjacent(const WorldModel& owner, const WorldModel& other, int f, const V& x, const V& edge_dir) const {
    const V& n = other.normals[static_cast<size_t>(f)];
    const auto& idx = other.model.faces[static_cast<size_t>(f)].vertices;
    V centroid = V::Zero();
    for (int i : idx) centroid += other.vertices[static_cast<size_t>(i)];
    centroid /= static_cast<double>(idx.size());
    // From an edge: across it into the face; from a vertex (no edge): toward the centroid.
    V u = edge_dir.isZero() ? V(centroid - x - n.dot(centroid - x) * n) : V(n.cross(edge_dir));
    if (u.norm() < 1e-12) return false;
    u.normalize();
    if (u.dot(centroid - x) < 0) u = -u;
    // Off the face by more than the contact tolerance, so a gap the detection accepts is
    // still bridged; into the face by less than half the way to its centroid.
    const double step = std::min(20 * tol_, 0.5 * (centroid - x).norm());
    for (double angle : {0.0, 0.4, -0.4, 0.8, -0.8, 1.2, -1.2}) {
      const V dir = Eigen::AngleAxisd(angle, n) * u;
      const V on_face = x + step * dir;
      if (!inside_face(other, f, on_face, 0)) continue;
      if (inside_solid(owner, on_face + 2 * tol_ * n)) return true;
    }
    return false;
  }

  // Point in polyhedron by ray parity, along a direction no model edge is likely to share.
  // Point in polyhedron by ray parity, voted over three rays in directions away from the
  // axes and diagonals, so one ray grazing an edge or a seam cannot decide it.
  static bool inside_solid(const WorldModel& w, const V& q) {
    static const V rays[] = {V(0.2113, 0.5774, 0.7887).normalized(), V(-0.6871, 0.1423, 0.7125).normalized(),
                             V(0.3342, -0.8817, 0.3330).normalized()};
    int inside_votes = 0;
    for (const V& ray : rays) {
      int crossings = 0;
      for (size_t f = 0; f < w.model.faces.size(); ++f) {
        const double denom = w.normals[f].dot(ray);
        if (std::abs(denom) < 1e-12) continue;
        const double t = (w.offsets[f] - w.normals[f].dot(q)) / denom;
        if (t <= 0) continue;
        if (inside_face(w, static_cast<int>(f), q + t * ray, 0)) ++crossings;
      }
      inside_votes += crossings % 2;
    }
    return inside_votes >= 2;
  }

  static bool has_convex_edge(const WorldModel& w, int v) {
    for (const auto& e : w.model.edges)
      if ((e.a == v || e.b == v) && e.kind == EdgeKind::kConvex) return true;
    return false;
  }

  void edges() {
    for (size_t gi = 0; gi < g_.model.edges.size(); ++gi) {
      const auto& ge = g_.model.edges[gi];
      if (ge.kind == EdgeKind::kFlat) continue;
      const V& a0 = g_.vertices[static_cast<size_t>(ge.a)];
      const V& a1 = g_.vertices[static_cast<size_t>(ge.b)];
      for (size_t ei = 0; ei < e_.model.edges.size(); ++ei) {
        const auto& ee = e_.model.edges[ei];
        if (ee.kind == EdgeKind::kFlat) continue;
        const V& b0 = e_.vertices[static_cast<size_t>(ee.a)];
        const V& b1 = e_.vertices[static_cast<size_t>(ee.b)];
        const V d1 = a1 - a0;
        const V d2 = b1 - b0;
        const V cross = d1.cross(d2);
        if (cross.norm() < 1e-6 * d1.norm() * d2.norm()) continue;  // parallel: vertex cases
        // Closest points of the two lines.
        const V r = a0 - b0;
        const double aa = d1.dot(d1), bb = d1.dot(d2), cc = d2.dot(d2), dd = d1.dot(r), ee2 = d2.dot(r);
        const double den = aa * cc - bb * bb;
        const double s = (bb * ee2 - cc * dd) / den;
        const double t = (aa * ee2 - bb * dd) / den;
        if (s <= 0 || s >= 1 || t <= 0 || t >= 1) continue;
        const V pa = a0 + s * d1;
        const V pb = b0 + t * d2;
        if ((pa - pb).norm() > tol_) continue;
        // Within the tolerance of an end, the vertex cases describe the contact.
        if ((pa - a0).norm() <= tol_ || (pa - a1).norm() <= tol_ || (pb - b0).norm() <= tol_ ||
            (pb - b1).norm() <= tol_)
          continue;
        // The normal points toward the grasped object: out of the environment's edge.
        const V outward =
            e_.normals[static_cast<size_t>(ee.face_left)] + e_.normals[static_cast<size_t>(ee.face_right)];
        V n = cross.normalized();
        if (n.dot(outward) < 0) n = -n;
        ContactElement el = make(ContactType::kEdgeEdge, 0.5 * (pa + pb), n);
        el.edge_grasped = d1.normalized();
        el.edge_environment = d2.normalized();
        out_.contacts.push_back({el, static_cast<int>(gi), static_cast<int>(ei), -1});
      }
    }
  }

  const WorldModel& g_;
  const WorldModel& e_;
  double tol_;
  int next_group_ = 0;
  std::set<int> environment_vertices_done_;  // environment vertices met by a grasped vertex
  ContactRelation out_;
};

}  // namespace

bool ContactRelation::singular() const {
  return std::any_of(contacts.begin(), contacts.end(), [](const auto& c) { return c.singular_group >= 0; });
}

std::vector<ContactElement> ContactRelation::elements() const {
  std::vector<ContactElement> out;
  for (const auto& c : contacts) out.push_back(c.element);
  return out;
}

ContactRelation detect_contacts(const Polyhedron& grasped, const Eigen::Isometry3d& world_T_grasped,
                                const Polyhedron& environment, const Eigen::Isometry3d& world_T_environment,
                                double tolerance_m) {
  const WorldModel g(grasped, world_T_grasped);
  const WorldModel e(environment, world_T_environment);
  return Detector(g, e, tolerance_m).run();
}

RelationAnalysis analyze_relation(const ContactRelation& relation) {
  RelationAnalysis out;
  out.singular = relation.singular();
  std::vector<ContactElement> regular;
  for (const auto& c : relation.contacts)
    if (c.singular_group < 0) regular.push_back(c.element);
  out.dofs = analyze_motion(regular);
  // Restricted DOFs: the rank of every row, singular alternatives included (2.20).
  const Eigen::MatrixXd all = normalized_rows(relation.elements());
  out.restricted_motion = numerical_rank(all);
  out.restricted_translation = numerical_rank(all.rightCols(3));
  out.true_singular_maintaining_motion =
      out.restricted_motion - out.dofs.motion.constraining - out.dofs.motion.detaching;
  out.true_singular_maintaining_translation =
      out.restricted_translation - out.dofs.translation.constraining - out.dofs.translation.detaching;
  return out;
}

}  // namespace mitori::contact
