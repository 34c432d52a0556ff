// A model's faces as the matcher and the ray caster query them, thousands of times per frame:
// each edge's start, direction, length and inward direction and each face's plane computed
// once per model, not per query. The answers are those of contact::inside_face and
// contact::closest_point_on_face up to rounding (the inside test is one dot product against
// the edge's precomputed inward direction, not a cross product per query). Pure: Eigen and
// libs/contact.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "mitori/contact/polyhedron.hpp"
#include "mitori/contact/solid.hpp"

namespace mitori::perception {

class ModelFaces {
 public:
  struct Edge {
    Eigen::Vector3d a;   // start
    Eigen::Vector3d ab;  // end - start
    double length = 0.0;
    double length2 = 0.0;
    Eigen::Vector3d inward;    // face normal x ab: into the polygon, |ab| long
    double inward_at_a = 0.0;  // inward . a
  };
  struct Face {
    Eigen::Vector3d normal;  // outward, unit
    double offset = 0.0;     // normal . x = offset on the plane
    Eigen::Vector3d origin;  // its first vertex
    size_t first_edge = 0, edge_count = 0;
  };

  explicit ModelFaces(const contact::Polyhedron& model) : box_(contact::bounding_box(model)) {
    for (const auto& f : model.faces) {
      Face face{f.normal, f.offset, model.vertices[static_cast<size_t>(f.vertices.front())], edges_.size(),
                f.vertices.size()};
      for (size_t i = 0; i < f.vertices.size(); ++i) {
        const Eigen::Vector3d& a = model.vertices[static_cast<size_t>(f.vertices[i])];
        const Eigen::Vector3d& b = model.vertices[static_cast<size_t>(f.vertices[(i + 1) % f.vertices.size()])];
        const Eigen::Vector3d ab = b - a;
        const Eigen::Vector3d inward = f.normal.cross(ab);
        edges_.push_back({a, ab, ab.norm(), ab.squaredNorm(), inward, inward.dot(a)});
      }
      faces_.push_back(face);
    }
    centre_ = (box_.low + box_.high) / 2;
    radius_ = (box_.high - box_.low).norm() / 2;
  }

  size_t size() const { return faces_.size(); }
  const Face& face(size_t f) const { return faces_[f]; }
  const contact::Box& box() const { return box_; }
  const Eigen::Vector3d& centre() const { return centre_; }  // of the bounding box
  double radius() const { return radius_; }                  // half its diagonal

  // contact::inside_face: `x` on face f's plane lies inside its polygon, `inset` from every edge.
  bool inside(size_t f, const Eigen::Vector3d& x, double inset = 0.0) const {
    const Face& face = faces_[f];
    for (size_t i = face.first_edge; i < face.first_edge + face.edge_count; ++i) {
      const Edge& e = edges_[i];
      // normal . (ab x (x - a)) = (normal x ab) . (x - a)
      if (!(e.inward.dot(x) - e.inward_at_a >= inset * e.length)) return false;
    }
    return true;
  }

  // contact::closest_point_on_face, given `projected`: `p` projected onto face f's plane.
  Eigen::Vector3d closest_point_from_plane(size_t f, const Eigen::Vector3d& projected) const {
    if (inside(f, projected)) return projected;
    const Face& face = faces_[f];
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best_point = face.origin;
    for (size_t i = face.first_edge; i < face.first_edge + face.edge_count; ++i) {
      const Edge& e = edges_[i];
      const Eigen::Vector3d c =
          e.length2 <= 0.0
              ? e.a
              : Eigen::Vector3d(e.a + std::clamp((projected - e.a).dot(e.ab) / e.length2, 0.0, 1.0) * e.ab);
      const double d = (c - projected).squaredNorm();
      if (d < best) {
        best = d;
        best_point = c;
      }
    }
    return best_point;
  }

  // contact::closest_surface_point.
  contact::SurfacePoint closest_surface_point(const Eigen::Vector3d& p) const {
    contact::SurfacePoint best;
    best.distance = std::numeric_limits<double>::infinity();
    for (size_t f = 0; f < faces_.size(); ++f) {
      const Face& face = faces_[f];
      const Eigen::Vector3d c = closest_point_from_plane(f, p - face.normal * face.normal.dot(p - face.origin));
      const double d = (c - p).norm();
      if (d < best.distance) best = {c, face.normal, d};
    }
    return best;
  }

  // contact::contains: the parity of the crossings of a ray from `p`.
  bool contains(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d& direction = contact::contains_ray_direction();
    int crossings = 0;
    for (size_t f = 0; f < faces_.size(); ++f) {
      const Face& face = faces_[f];
      const double rate = face.normal.dot(direction);
      if (std::abs(rate) < 1e-12) continue;
      const double t = (face.offset - face.normal.dot(p)) / rate;
      if (t > 0.0 && inside(f, p + t * direction)) ++crossings;
    }
    return crossings % 2 == 1;
  }

 private:
  std::vector<Face> faces_;
  std::vector<Edge> edges_;
  contact::Box box_;
  Eigen::Vector3d centre_;
  double radius_ = 0.0;
};

}  // namespace mitori::perception
