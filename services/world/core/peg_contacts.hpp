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

// The peg as a prism, for the block's edge points: whether a point (peg frame) lies inside it,
// and which face it leaves through.
class PegPrism {
 public:
  explicit PegPrism(const PairGeometry& geometry);
  // For a convex edge's point p inside the peg, with `face_normals` (peg_R_normals turns them
  // into the peg frame): through the nearest face that the point can push, i.e. whose inward
  // direction lies within 60 degrees of one of those normals, else the nearest; nothing outside.
  // A penalty contact lets the peg sink a few microns into the face it slides on, so the rim it
  // slides off stands that much above its bottom: by depth alone the rim would then be nearer
  // the peg's leading side than its bottom, and hold it back. The faces looked at are the cap
  // on the point's half of the length and the sides facing away from the axis towards it
  // (normal . p >= 0; for a box, the nearer of each pair); for a non-convex section every side,
  // the depth the distance to its edge of the section.
  std::optional<Penetration> edge_point_penetration(const Eigen::Vector3d& p,
                                                    const std::vector<Eigen::Vector3d>& face_normals,
                                                    const Eigen::Matrix3d& peg_R_normals) const;

 private:
  struct Side {
    Eigen::Vector2d normal;  // outward
    double offset_m;         // normal . x on the side's plane
    Eigen::Vector2d a, b;    // its edge of the section
  };
  std::vector<Side> sides_;  // those most along x first (a box's x faces, then its y faces)
  parts::Polygon2d section_;
  bool convex_ = true;
  double half_length_m_ = 0;
};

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
  // An axis-aligned box.
  struct Box {
    Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();
  };
  // The models with the hole already widened by the clearance (core/peg_contacts.cpp).
  struct Widened {};
  PegContacts(const PegInHoleModels& widened, const Eigen::Isometry3d& world_T_block, const ContactMaterial& material,
              double spacing_m, Widened);

  // For a point inside the block (block frame), the shortest way out through the block's real
  // surface: inside its outer box and not in the hole, out through the nearest of its faces.
  std::optional<Penetration> block_penetration(const Eigen::Vector3d& p_block) const;
  void push(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double depth_m, double length_m,
            ContactSource source);

  ContactMaterial material_;
  double stiffness_per_length_n_m2_;
  contact::Polyhedron block_;
  PairGeometry geometry_;  // with the hole widened as block_ is
  PegPrism peg_;
  Box block_box_;              // around the block, block frame
  Box peg_box_;                // around the peg, peg frame
  double peg_radius2_m2_ = 0;  // squared, of the sphere around its centre of mass that holds it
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
