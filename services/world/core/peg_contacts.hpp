// The contact points between the peg and its environment (the holed block, the table) and the
// penalty forces they make, with the derivatives the implicit integrator needs. Internal to
// world_core; ContactPhysics (contact_physics.hpp) explains the contact model.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "mitori/world/contact_physics.hpp"

namespace mitori::world {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// J^T J, where J (v, w) = v + w x r is the velocity of a point at r from the centre of mass:
// minus the derivative of the wrench of a unit spring (or damper) at that point, the same on
// every axis, with respect to the body's motion (or velocity).
Matrix6d point_spring(const Eigen::Vector3d& r);

// A point of a model's edge, model frame, standing for `length_m` of edge around it.
struct EdgeSample {
  Eigen::Vector3d point_m;
  double length_m = 0;
  // The outward normals of the faces that meet at the point (two along an edge, more at a
  // vertex): the directions the point can push what touches it.
  std::vector<Eigen::Vector3d> face_normals;
};
// Points along the convex edges of `model`, at most `spacing_m` apart, each vertex once
// (contact::edge_samples repeats a vertex for every edge, keeps concave edges, and does not
// say what length a point stands for). Concave edges are left out: one is inside the convex
// peg only where the peg's own edges are inside the faces beside it, and those push already.
std::vector<EdgeSample> convex_edge_samples(const contact::Polyhedron& model, double spacing_m);

// The shortest way out of a solid for a point inside it.
struct Penetration {
  double depth_m = 0;
  Eigen::Vector3d normal;  // unit, the way out, the solid's frame
};
// For a point inside `box`, through its nearest face; nothing outside.
std::optional<Penetration> box_penetration(const AlignedBox& box, const Eigen::Vector3d& p);
// As box_penetration, for a convex edge's point with `face_normals` (box_R_normals turns them
// into the box frame): through the
// nearest face that the point can push, i.e. whose inward direction lies within 60 degrees of
// one of those normals, else the nearest. A penalty contact lets the peg sink a few microns into
// the face it slides on, so the rim it slides off stands that much above its bottom: by depth
// alone the rim would then be nearer the peg's leading side than its bottom, and hold it back.
std::optional<Penetration> edge_point_penetration(const AlignedBox& box, const Eigen::Vector3d& p,
                                                  const std::vector<Eigen::Vector3d>& face_normals,
                                                  const Eigen::Matrix3d& box_R_normals);

class PegContacts {
 public:
  PegContacts(const PegInHoleModels& models, const Eigen::Isometry3d& world_T_block, const ContactMaterial& material,
              double spacing_m);

  // The contact forces on the peg at world_T_peg, its centre of mass at centre_world moving
  // with `velocity` (linear, then angular; world).
  void update(const Eigen::Isometry3d& world_T_peg, const Eigen::Vector3d& centre_world, const Vector6d& velocity);

  // Force, then torque about the centre of mass; world.
  const Vector6d& wrench() const { return wrench_; }
  // d wrench / d(displacement, small rotation) and d wrench / d velocity, symmetric negative
  // semidefinite: the normal springs and dampers and the friction's viscous part. The normals'
  // turning with the peg and friction's dependence on the normal force are left out.
  const Matrix6d& stiffness() const { return stiffness_; }
  const Matrix6d& damping() const { return damping_; }
  double max_depth_m() const { return max_depth_m_; }
  const std::vector<ContactForce>& contacts() const { return contacts_; }

 private:
  // The models with the hole already widened by the clearance (core/peg_contacts.cpp).
  struct Widened {};
  PegContacts(const PegInHoleModels& widened, const Eigen::Isometry3d& world_T_block, const ContactMaterial& material,
              double spacing_m, Widened);

  // For a point inside the block (block frame), the shortest way out through the block's real
  // surface: its convex pieces tell inside from outside, but their shared faces are not surface.
  std::optional<Penetration> block_penetration(const Eigen::Vector3d& p_block) const;
  void push(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double depth_m, double length_m,
            ContactSource source);

  ContactMaterial material_;
  double stiffness_per_length_n_m2_;
  contact::Polyhedron block_;
  std::vector<AlignedBox> block_pieces_;
  AlignedBox block_box_;  // around the block, block frame
  AlignedBox peg_box_;    // the peg, peg frame
  Eigen::Isometry3d world_T_block_;
  std::vector<EdgeSample> peg_samples_;    // peg frame
  std::vector<EdgeSample> block_samples_;  // world frame

  // The current evaluation.
  Eigen::Vector3d centre_world_ = Eigen::Vector3d::Zero();
  Vector6d velocity_ = Vector6d::Zero();
  Vector6d wrench_ = Vector6d::Zero();
  Matrix6d stiffness_ = Matrix6d::Zero();
  Matrix6d damping_ = Matrix6d::Zero();
  double max_depth_m_ = 0;
  std::vector<ContactForce> contacts_;
};

}  // namespace mitori::world
