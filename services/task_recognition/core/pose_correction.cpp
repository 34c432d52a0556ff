#include "mitori/task_recognition/pose_correction.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "mitori/contact/solid.hpp"

namespace mitori::task_recognition {

namespace {

using contact::ContactType;
using contact::DetectedContact;
using contact::Polyhedron;
using V = Eigen::Vector3d;

struct Plane {
  V normal;  // outward, world
  V point;   // any point of the face, world
};

Plane face_plane(const Polyhedron& model, int face, const Eigen::Isometry3d& pose) {
  const auto& f = model.faces.at(static_cast<size_t>(face));
  return {pose.linear() * f.normal, pose * model.vertices.at(static_cast<size_t>(f.vertices.front()))};
}

V vertex(const Polyhedron& model, int index, const Eigen::Isometry3d& pose) {
  return pose * model.vertices.at(static_cast<size_t>(index));
}

struct Line {
  V point;
  V direction;
};

Line edge_line(const Polyhedron& model, int edge, const Eigen::Isometry3d& pose) {
  const auto& e = model.edges.at(static_cast<size_t>(edge));
  const V a = vertex(model, e.a, pose);
  return {a, vertex(model, e.b, pose) - a};
}

// Vertex v of the grasped object on face (n, f) of the environment (eq. 3.3):
//   e = n . (R v + T - f)  ->  de/dT = n,  de/dr = v x n.
ContactResidual vertex_on_face(const V& v, const Plane& face, const V& pivot) {
  ContactResidual r;
  r.value = face.normal.dot(v - face.point);
  r.row << face.normal.transpose(), (v - pivot).cross(face.normal).transpose();
  return r;
}

// Vertex u of the environment on face (n, p) of the grasped object (eq. 3.5):
//   e = R n . (u - R p - T)  ->  de/dT = -n,  de/dr = n x u.
ContactResidual face_on_vertex(const Plane& face, const V& u, const V& pivot) {
  ContactResidual r;
  r.value = face.normal.dot(u - face.point);
  r.row << -face.normal.transpose(), face.normal.cross(u - pivot).transpose();
  return r;
}

// Edge (p1, e1) of the grasped object against edge (p2, e2) of the environment (eq. 3.7): the
// signed distance between the two lines along m = e1 x e2 / |e1 x e2|,
//   e = m . (p2 - R p1 - T),
// where m turns with e1. With g = (I - m m^T)(p2 - p1):
//   de/dT = -m,  de/dr = ((g . e1) e2 - (e1 . e2) g) / |e1 x e2| - p1 x m.
ContactResidual edge_on_edge(const Line& grasped, const Line& environment, const V& pivot) {
  const V w = grasped.direction.cross(environment.direction);
  const double length = w.norm();
  // Edges that have become parallel (the correction lined the peg's edge up with the rim's)
  // have no distance along a common normal: the element holds along its whole length and
  // says nothing more than the elements at its ends, so it constrains nothing here.
  if (length < 1e-9) return {};
  const V m = w / length;
  const V d = environment.point - grasped.point;
  const V g = d - m * m.dot(d);
  ContactResidual r;
  r.value = m.dot(d);
  const V by_r =
      (g.dot(grasped.direction) * environment.direction - grasped.direction.dot(environment.direction) * g) / length -
      (grasped.point - pivot).cross(m);
  r.row << -m.transpose(), by_r.transpose();
  return r;
}

// Applies q = [T; r] about `pivot`: x -> R(r) (x - pivot) + pivot + T.
Eigen::Isometry3d moved(const Eigen::Isometry3d& pose, const Eigen::Matrix<double, 6, 1>& q, const V& pivot) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  const V r = q.tail<3>();
  if (r.norm() > 0.0) step.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  step.translation() = pivot - step.linear() * pivot + q.head<3>();
  return step * pose;
}

// Where a contact is at the measured pose (not where detection found it, which may have been
// another pose): the grasped vertex, the environment vertex, or the grasped edge's middle.
V contact_point(const DetectedContact& c, const Polyhedron& grasped, const Eigen::Isometry3d& pose,
                const Polyhedron& environment, const Eigen::Isometry3d& world_T_environment) {
  switch (c.element.type) {
    case ContactType::kVertexFace: return vertex(grasped, c.grasped_feature, pose);
    case ContactType::kFaceVertex: return vertex(environment, c.environment_feature, world_T_environment);
    case ContactType::kEdgeEdge: {
      const Line l = edge_line(grasped, c.grasped_feature, pose);
      return l.point + 0.5 * l.direction;
    }
  }
  return c.element.point;
}

// The elements that take part: every non-singular one, and per singular group the one
// closest to holding at `pose`.
std::vector<const DetectedContact*> active_contacts(const contact::ContactRelation& relation, const Polyhedron& grasped,
                                                    const Eigen::Isometry3d& pose, const Polyhedron& environment,
                                                    const Eigen::Isometry3d& world_T_environment) {
  std::vector<const DetectedContact*> active;
  std::map<int, std::pair<const DetectedContact*, double>> best_of_group;
  for (const auto& c : relation.contacts) {
    if (c.singular_group < 0) {
      active.push_back(&c);
      continue;
    }
    const double size = std::abs(contact_residual(c, grasped, pose, environment, world_T_environment).value);
    auto [it, inserted] = best_of_group.try_emplace(c.singular_group, &c, size);
    if (!inserted && size < it->second.second) it->second = {&c, size};
  }
  for (const auto& [group, best] : best_of_group) active.push_back(best.first);
  return active;
}

// Half the diagonal of the model's bounding box: how far a turn of 1 rad moves its surface,
// roughly.
double object_size_m(const Polyhedron& model) {
  if (model.vertices.empty()) return 1.0;
  const contact::Box box = contact::bounding_box(model);
  return std::max(0.5 * (box.high - box.low).norm(), 1e-6);
}

double rms(const std::vector<ContactResidual>& residuals) {
  if (residuals.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& r : residuals) sum += r.value * r.value;
  return std::sqrt(sum / static_cast<double>(residuals.size()));
}

}  // namespace

ContactResidual contact_residual(const DetectedContact& c, const Polyhedron& grasped,
                                 const Eigen::Isometry3d& world_T_grasped, const Polyhedron& environment,
                                 const Eigen::Isometry3d& world_T_environment, const V& pivot) {
  switch (c.element.type) {
    case ContactType::kVertexFace:
      return vertex_on_face(vertex(grasped, c.grasped_feature, world_T_grasped),
                            face_plane(environment, c.environment_feature, world_T_environment), pivot);
    case ContactType::kFaceVertex:
      return face_on_vertex(face_plane(grasped, c.grasped_feature, world_T_grasped),
                            vertex(environment, c.environment_feature, world_T_environment), pivot);
    case ContactType::kEdgeEdge:
      return edge_on_edge(edge_line(grasped, c.grasped_feature, world_T_grasped),
                          edge_line(environment, c.environment_feature, world_T_environment), pivot);
  }
  throw std::invalid_argument("unknown contact type");
}

PoseCorrection correct_pose(const contact::ContactRelation& relation, const Polyhedron& grasped,
                            const Eigen::Isometry3d& measured, const Polyhedron& environment,
                            const Eigen::Isometry3d& world_T_environment, const CorrectionOptions& options) {
  PoseCorrection out;
  out.world_T_grasped = measured;
  const auto active = active_contacts(relation, grasped, measured, environment, world_T_environment);
  V pivot = V::Zero();
  for (const auto* c : active) pivot += contact_point(*c, grasped, measured, environment, world_T_environment);
  if (!active.empty()) pivot /= static_cast<double>(active.size());
  auto residuals_at = [&](const Eigen::Isometry3d& pose, const V& about) {
    std::vector<ContactResidual> rs;
    rs.reserve(active.size());
    for (const auto* c : active)
      rs.push_back(contact_residual(*c, grasped, pose, environment, world_T_environment, about));
    return rs;
  };
  auto residuals = residuals_at(measured, pivot);
  out.rms_before_m = rms(residuals);
  out.rms_after_m = out.rms_before_m;
  if (active.empty()) {
    out.converged = true;
    return out;
  }
  // Turns count at the object's size, so that translation and rotation weigh alike in the
  // SVD and one threshold (CorrectionOptions::min_constraint) holds for both.
  const double size = object_size_m(grasped);
  for (out.iterations = 1; out.iterations <= options.max_iterations; ++out.iterations) {
    Eigen::MatrixXd rows(static_cast<Eigen::Index>(residuals.size()), 6);
    Eigen::VectorXd values(static_cast<Eigen::Index>(residuals.size()));
    for (size_t i = 0; i < residuals.size(); ++i) {
      rows.row(static_cast<Eigen::Index>(i)) << residuals[i].row.head<3>(), residuals[i].row.tail<3>() / size;
      values(static_cast<Eigen::Index>(i)) = residuals[i].value;
    }
    // rows q = -values in the least-squares sense; the SVD's pseudo-inverse moves the object
    // only in the directions the contacts constrain (eq. 3.14 and the SVD that follows it).
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(rows, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd& strength = svd.singularValues();
    Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::Zero();
    out.rank = 0;
    for (Eigen::Index k = 0; k < strength.size(); ++k) {
      if (strength(k) < options.min_constraint) continue;
      ++out.rank;
      q -= svd.matrixV().col(k) * (svd.matrixU().col(k).dot(values) / strength(k));
    }
    q.tail<3>() /= size;
    // The pivot moves with the object, so that every step turns about the same contacts.
    const Eigen::Isometry3d next = moved(out.world_T_grasped, q, pivot);
    const V next_pivot = pivot + q.head<3>();
    auto next_residuals = residuals_at(next, next_pivot);
    const double next_rms = rms(next_residuals);
    // Where the elements cannot all hold at once (a fit with clearance: the peg's corners on
    // opposite walls), the residual falls to a floor; further steps only trade one element's
    // error for another's and walk the object along what the elements barely pin. The
    // correction ends there, at the better pose.
    const bool stalled = next_rms > out.rms_after_m * (1.0 - options.min_improvement);
    if (next_rms < out.rms_after_m) {
      out.world_T_grasped = next;
      out.rms_after_m = next_rms;
      pivot = next_pivot;
      residuals = std::move(next_residuals);
    }
    if (stalled || q.norm() < options.step_tolerance) {
      out.converged = true;
      break;
    }
  }
  out.iterations = std::min(out.iterations, options.max_iterations);
  return out;
}

}  // namespace mitori::task_recognition
