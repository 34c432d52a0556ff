#include "mitori/contact/solid.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mitori::contact {

namespace {

using V = Eigen::Vector3d;

V closest_on_segment(const V& a, const V& b, const V& p) {
  const V ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

// The rotation and translation taking points `from` onto `to` (least squares, Kabsch), proper.
Eigen::Isometry3d fitted(const std::vector<V>& from, const std::vector<V>& to) {
  V cf = V::Zero(), ct = V::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    cf += from[i];
    ct += to[i];
  }
  cf /= static_cast<double>(from.size());
  ct /= static_cast<double>(to.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) h += (from[i] - cf) * (to[i] - ct).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  Eigen::Isometry3d s = Eigen::Isometry3d::Identity();
  s.linear() = svd.matrixV() * d * svd.matrixU().transpose();
  s.translation() = ct - s.linear() * cf;
  return s;
}

bool maps_onto_itself(const Polyhedron& model, const Eigen::Isometry3d& s, double tolerance) {
  for (const V& v : model.vertices) {
    const V image = s * v;
    if (std::none_of(model.vertices.begin(), model.vertices.end(),
                     [&](const V& w) { return (w - image).norm() < tolerance; }))
      return false;
  }
  for (const auto& f : model.faces) {
    const V normal = s.linear() * f.normal;
    const double offset = normal.dot(s * model.vertices[static_cast<size_t>(f.vertices.front())]);
    if (std::none_of(model.faces.begin(), model.faces.end(), [&](const Face& g) {
          return (g.normal - normal).norm() < 1e-6 && std::abs(g.offset - offset) < tolerance;
        }))
      return false;
  }
  return true;
}

}  // namespace

Box bounding_box(const Polyhedron& model) {
  Box box{model.vertices.front(), model.vertices.front()};
  for (const V& v : model.vertices) {
    box.low = box.low.cwiseMin(v);
    box.high = box.high.cwiseMax(v);
  }
  return box;
}

V closest_point_on_face(const Polyhedron& model, size_t face_index, const V& p) {
  const auto& face = model.faces.at(face_index);
  const V origin = model.vertices[static_cast<size_t>(face.vertices.front())];
  const V projected = p - face.normal * face.normal.dot(p - origin);
  if (inside_face(model, face, projected)) return projected;
  double best = std::numeric_limits<double>::infinity();
  V best_point = origin;
  const size_t n = face.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    const V c = closest_on_segment(model.vertices[static_cast<size_t>(face.vertices[i])],
                                   model.vertices[static_cast<size_t>(face.vertices[(i + 1) % n])], projected);
    const double d = (c - projected).squaredNorm();
    if (d < best) {
      best = d;
      best_point = c;
    }
  }
  return best_point;
}

SurfacePoint closest_surface_point(const Polyhedron& model, const V& p) {
  SurfacePoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const V c = closest_point_on_face(model, f, p);
    const double d = (c - p).norm();
    if (d < best.distance) best = {c, model.faces[f].normal, d};
  }
  return best;
}

const V& contains_ray_direction() {
  static const V direction = V(0.5773, 0.5821, 0.5726).normalized();
  return direction;
}

bool contains(const Polyhedron& model, const V& p) {
  const V& direction = contains_ray_direction();
  int crossings = 0;
  for (const auto& face : model.faces) {
    const double rate = face.normal.dot(direction);
    if (std::abs(rate) < 1e-12) continue;
    const double t = (face.offset - face.normal.dot(p)) / rate;
    if (t <= 0.0) continue;
    if (inside_face(model, face, p + t * direction)) ++crossings;
  }
  return crossings % 2 == 1;
}

std::vector<V> edge_samples(const Polyhedron& model, double spacing) {
  std::vector<V> out;
  for (const auto& e : model.edges) {
    if (e.kind == EdgeKind::kFlat) continue;
    const V& a = model.vertices[static_cast<size_t>(e.a)];
    const V& b = model.vertices[static_cast<size_t>(e.b)];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int i = 0; i <= steps; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / steps));
  }
  return out;
}

std::vector<Eigen::Isometry3d> symmetries(const Polyhedron& model) {
  // A motion onto itself takes the first face's vertex loop onto some face's loop with as many
  // vertices, in the same turning order (a proper motion keeps the outward side out): try each
  // such face at each rotation of its loop and keep the motions that map everything.
  std::vector<Eigen::Isometry3d> out{Eigen::Isometry3d::Identity()};
  const auto& first = model.faces.front();
  std::vector<V> from;
  for (const int i : first.vertices) from.push_back(model.vertices[static_cast<size_t>(i)]);
  const double tolerance = 1e-6;
  for (const auto& face : model.faces) {
    const size_t n = face.vertices.size();
    if (n != first.vertices.size()) continue;
    for (size_t shift = 0; shift < n; ++shift) {
      std::vector<V> to;
      for (size_t i = 0; i < n; ++i) to.push_back(model.vertices[static_cast<size_t>(face.vertices[(i + shift) % n])]);
      const Eigen::Isometry3d s = fitted(from, to);
      bool exact = true;
      for (size_t i = 0; i < n && exact; ++i) exact = (s * from[i] - to[i]).norm() < tolerance;
      if (!exact || !maps_onto_itself(model, s, tolerance)) continue;
      const bool known = std::any_of(out.begin(), out.end(), [&](const Eigen::Isometry3d& o) {
        return (o.matrix() - s.matrix()).cwiseAbs().maxCoeff() < 1e-6;
      });
      if (!known) out.push_back(s);
    }
  }
  return out;
}

double yaw_period_rad(const std::vector<Eigen::Isometry3d>& symmetries) {
  double period = 2 * M_PI;
  for (const auto& s : symmetries) {
    const Eigen::Matrix3d r = s.linear();
    if (r(2, 2) < 1 - 1e-9) continue;  // it tilts the axis: not a turn about z
    const double turn = std::atan2(r(1, 0), r(0, 0));
    const double angle = turn < 0 ? turn + 2 * M_PI : turn;
    if (angle > 1e-6 && angle < period) period = angle;
  }
  return period;
}

Eigen::Isometry3d nearest_alike(const Eigen::Isometry3d& pose, const std::vector<Eigen::Isometry3d>& symmetries,
                                const Eigen::Isometry3d& reference) {
  Eigen::Isometry3d best = pose;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& s : symmetries) {
    const Eigen::Isometry3d alike = pose * s;
    const double turn = Eigen::AngleAxisd(Eigen::Matrix3d(reference.linear().transpose() * alike.linear())).angle();
    const double cost = std::abs(turn) + (alike.translation() - reference.translation()).norm() / 0.01;
    if (cost < best_cost) {
      best_cost = cost;
      best = alike;
    }
  }
  return best;
}

Eigen::Isometry3d upright_alike(const Eigen::Isometry3d& pose, const std::vector<Eigen::Isometry3d>& symmetries,
                                const Eigen::Vector3d& up) {
  Eigen::Isometry3d best = pose;
  double best_up = -std::numeric_limits<double>::infinity(), best_turn = 0;
  for (const auto& s : symmetries) {
    const Eigen::Isometry3d alike = pose * s;
    const double along = alike.linear().col(2).dot(up.normalized());
    const double turn = std::abs(Eigen::AngleAxisd(s.linear()).angle());
    if (along > best_up + 1e-6 || (along > best_up - 1e-6 && turn < best_turn)) {
      best_up = along;
      best_turn = turn;
      best = alike;
    }
  }
  return best;
}

}  // namespace mitori::contact
