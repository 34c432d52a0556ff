// A polyhedron as a solid: the closest point of a face, whether a point lies inside, points
// along its edges, and the rigid motions that map the model onto itself. Perception uses them
// to keep a grasped part out of the object it touches, and scoring to compare poses up to the
// part's symmetry. Pure: Eigen only.
#pragma once

#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

#include "mitori/contact/polyhedron.hpp"

namespace mitori::contact {

struct Box {
  Eigen::Vector3d low, high;  // corners, model coordinates
};
// The axis-aligned box around the model's vertices.
Box bounding_box(const Polyhedron& model);

// Whether `x`, on the plane of convex face `face`, lies inside its polygon, at least `inset`
// from every edge (inline: ray casting asks it for every point and face).
inline bool inside_face(const Polyhedron& model, const Face& face, const Eigen::Vector3d& x, double inset = 0.0) {
  const size_t n = face.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = model.vertices[static_cast<size_t>(face.vertices[i])];
    const Eigen::Vector3d& b = model.vertices[static_cast<size_t>(face.vertices[(i + 1) % n])];
    if (!(face.normal.dot((b - a).cross(x - a)) >= inset * (b - a).norm())) return false;
  }
  return true;
}

// The closest point of convex face `face` of `model` to `p` (model coordinates).
Eigen::Vector3d closest_point_on_face(const Polyhedron& model, size_t face, const Eigen::Vector3d& p);

struct SurfacePoint {
  Eigen::Vector3d point;   // on the surface
  Eigen::Vector3d normal;  // outward, of the face the point lies on
  double distance = 0.0;   // from the query point
};
// The closest point of the whole surface (every face) to `p`.
SurfacePoint closest_surface_point(const Polyhedron& model, const Eigen::Vector3d& p);

// Whether `p` lies inside the closed surface (by the parity of a ray's crossings, so it holds
// for non-convex models such as the holed block). Points on the surface may go either way.
bool contains(const Polyhedron& model, const Eigen::Vector3d& p);
// The direction of that ray: one no face or edge of the catalogue's parts lies along, so that
// it meets faces inside their polygons, not on their borders.
const Eigen::Vector3d& contains_ray_direction();

// Points along the model's convex and concave edges (flat edges lie inside a face), at most
// `spacing` apart, ends included: where one solid first enters another.
std::vector<Eigen::Vector3d> edge_samples(const Polyhedron& model, double spacing);

// Every proper rigid motion S (model coordinates) that maps the model onto itself: its
// vertices onto its vertices and its faces onto its faces. Identity first. The square peg has
// eight (quarter turns about its axis, each with or without turning it end for end).
std::vector<Eigen::Isometry3d> symmetries(const Polyhedron& model);

// The smallest turn about the model's z axis among `symmetries` (2 pi when none turns about
// z): a search over the yaw of an upright part need only cover [0, it).
double yaw_period_rad(const std::vector<Eigen::Isometry3d>& symmetries);

// Of the poses `pose * S` (S in `symmetries`), in which the model looks the same, the nearest to
// `reference`: the least turn, then the least shift (a peg turned end for end moves its origin
// to the other end), a centimetre counted as a radian. Keeps features numbered as they were.
Eigen::Isometry3d nearest_alike(const Eigen::Isometry3d& pose, const std::vector<Eigen::Isometry3d>& symmetries,
                                const Eigen::Isometry3d& reference);

// Of the poses `pose * S`, the one whose model z axis (the axis the part goes in along, the
// models' convention) is nearest `up`, then the least turn from `pose`: a first sighting of a
// part that is alike end for end, taken as the demonstrator holds it rather than as a search
// happened to land.
Eigen::Isometry3d upright_alike(const Eigen::Isometry3d& pose, const std::vector<Eigen::Isometry3d>& symmetries,
                                const Eigen::Vector3d& up);

}  // namespace mitori::contact
