// Contact physics of the simulated peg-in-hole: the peg is a rigid body held by the fingers'
// soft grasp (a 6-D spring-damper to the hand) and pushed against the holed block and the table
// by penalty contacts that come from the polyhedral models, so that a bad strategy jams, tilts
// or misses and a compliant one goes in. The world service steps it with the hand's pose.
// Pure: Eigen and libs/contact. No clock, no threads, no randomness: the same calls give
// bit-identical results, as fast as the machine runs.
//
// Frames: the world's (z up, the table top is the plane z = 0), the block's (world_T_block, the
// block standing on the table), the peg's (that of models/peg.off: origin at the centre of its
// bottom face, +z along its axis) and the hand's (world_T_hand, the caller's).
//
// Contacts. Points along the peg's edges that lie inside the block (or below the table), and
// points along the block's convex edges (the hole's rim, the outer edges) that lie inside the
// peg, each push the peg out the shortest way, with a force that grows with the depth, is damped, and has regularised Coulomb friction. A face lying on a face
// touches along the boundary of their overlap, which is made of exactly these edges; so each
// point stands for the length of edge around it, and a contact's stiffness is
// stiffness_n_m x (edge length in contact) / kContactReferenceLengthM whatever the spacing (but
// for a vertex, which stands for half a spacing along each of its edges: the peg lying flat is
// 3 % stiffer at 2 mm, one of its bottom corners counting half a step up its vertical edge).
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "mitori/spatial/spatial.hpp"
#include "mitori/world/geometry.hpp"

namespace mitori::world {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// The fingers' low stiffness (the "hardware spring" of thesis 5.1): a spring-damper from the
// hand frame to where the hand would be if the grasp were relaxed (its origin, and the rotation
// vector between the two), the same on every axis.
struct GraspCompliance {
  double translation_n_m = 3000;
  double rotation_nm_rad = 3;
  // Of critical damping: for the peg's mass on the translation spring, for its inertia about a
  // transverse axis through its centre on the rotation spring.
  double damping_ratio = 0.7;
};

// The edge length in contact of which ContactMaterial::stiffness_n_m is the stiffness: one
// side of the peg lying on a face.
inline constexpr double kContactReferenceLengthM = 0.03;

struct ContactMaterial {
  // 100 N on one side of the peg penetrates 0.1 mm, on a corner of the
  // peg tilted 1 to 2 degrees 0.2 to 0.3 mm (its contact lengthens as it goes in).
  double stiffness_n_m = 1e6;
  // Damping per stiffness (N s/m per N/m), so it too is independent of the spacing: 0.5 ms
  // damps the peg lying flat on a face about critically.
  double damping_s = 5e-4;
  double friction = 0.3;  // Coulomb
  // Below this sliding speed friction is viscous (it grows from zero), which keeps it smooth;
  // the price is that a tangential load below the friction limit creeps at up to this speed.
  // At 1 mm/s a peg jammed on the rim crept 0.3 mm/s; at 0.1 mm/s, 0.02 mm/s, and the implicit
  // step is as stable.
  double slip_speed_m_s = 1e-4;
  // The fit of the real parts where the CAD gives it as zero (the shipped square pair): the hole
  // is this much wider on every side than the model says (core/peg_contacts.cpp,
  // with_clearance). A clearance the CAD gives (PairGeometry::clearance_m > 0) is the real
  // one, and this is not added.
  double clearance_m = 1e-4;
};

struct PhysicsOptions {
  GraspCompliance grasp;
  ContactMaterial material;
  double peg_mass_kg = 0.19;  // aluminium; the inertia is that of the model's prism
  // The longest integration step a step() is divided into. The implicit step is stable at any
  // length; 1 ms and 0.1 ms gave a jam's forces within 0.5 % of each other.
  double substep_s = 5e-4;
  double sample_spacing_m = 2e-3;  // between contact points along the edges
  bool gravity = true;
};

// Which solid's edge point the contact is.
enum class ContactSource { kPegInBlock, kBlockInPeg, kPegOnTable };

// One contact point's force on the peg; world frame.
struct ContactForce {
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_world = Eigen::Vector3d::Zero();  // unit: the way the environment pushes the peg
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();   // normal force and friction
  double depth_m = 0;                                      // into the block (its hole widened, see clearance_m)
  ContactSource source = ContactSource::kPegInBlock;
};

struct PhysicsStep {
  Eigen::Isometry3d world_T_peg = Eigen::Isometry3d::Identity();
  // What the fingers exert ON the peg: force (N), then torque (N m) about the hand frame's
  // origin, both in the hand frame; zero when not grasped. A wrist force sensor reads minus
  // this (plus the hand's own weight).
  spatial::Wrench grasp_wrench_hand;
  // The sum of the contact forces on the peg: force (N), then torque (N m) about the peg's
  // origin, world frame.
  spatial::Wrench contact_wrench_world;
  // Over the step's substeps: the largest magnitude of the summed contact force, and the
  // deepest penetration of any contact point.
  double peak_contact_force_n = 0;
  double max_depth_m = 0;
  std::vector<ContactForce> contacts;  // at the end of the step, pushing points only
};

class PegContacts;  // the contact points and the penalty law, kept out of this header (core/)

class ContactPhysics {
 public:
  // The peg starts at rest at the world's origin, standing on the table, not grasped. Throws
  // std::invalid_argument naming the option and its value when one is out of range.
  ContactPhysics(const PegInHoleModels& models, const Eigen::Isometry3d& world_T_block,
                 const PhysicsOptions& options = {});
  ~ContactPhysics();
  ContactPhysics(ContactPhysics&&) noexcept;
  ContactPhysics& operator=(ContactPhysics&&) noexcept;
  ContactPhysics(const ContactPhysics&) = delete;
  ContactPhysics& operator=(const ContactPhysics&) = delete;

  // The fingers close on the peg: it is put at rest at world_T_hand * hand_T_peg, which is
  // also the grasp spring's rest offset.
  void grasp(const Eigen::Isometry3d& world_T_hand, const Eigen::Isometry3d& hand_T_peg);
  // The fingers open: from now on only the contacts, the table and gravity act on the peg.
  void release();
  // Puts the peg at rest at world_T_peg, not grasped.
  void place(const Eigen::Isometry3d& world_T_peg);

  // The hand moved from its last pose (grasp()'s or the last step's) to world_T_hand over
  // dt_s, at constant velocity; advances the peg with equal substeps no longer than
  // substep_s. Not grasped, the hand's pose is only remembered. The result is valid until the
  // next call. Throws std::invalid_argument when dt_s is not in (0, 1] s.
  const PhysicsStep& step(const Eigen::Isometry3d& world_T_hand, double dt_s);

  Eigen::Isometry3d world_T_peg() const;
  bool grasped() const { return grasped_; }

 private:
  struct GraspLoad {
    Eigen::Vector3d point;  // the hand frame's origin as the peg carries it
    Eigen::Vector3d force;  // on the peg at `point`
    Eigen::Vector3d couple;
  };
  GraspLoad grasp_load(const Eigen::Isometry3d& world_T_hand, const Vector6d& hand_velocity) const;
  void put_at_rest(const Eigen::Isometry3d& world_T_peg);
  void substep(double h_s, const Eigen::Isometry3d& world_T_hand, const Vector6d& hand_velocity);
  void report(const Eigen::Isometry3d& world_T_hand, const Vector6d& hand_velocity);

  PhysicsOptions options_;
  std::unique_ptr<PegContacts> contacts_;
  Eigen::Vector3d centre_peg_m_;   // the centre of mass, peg frame
  Eigen::Matrix3d inertia_kg_m2_;  // about it, peg frame
  double translation_damping_n_s_m_;
  double rotation_damping_nm_s_rad_;

  Eigen::Vector3d centre_world_m_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond world_q_peg_ = Eigen::Quaterniond::Identity();
  Vector6d velocity_ = Vector6d::Zero();  // of the centre of mass, then angular; world
  bool grasped_ = false;
  Eigen::Isometry3d hand_T_peg_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d world_T_hand_ = Eigen::Isometry3d::Identity();
  PhysicsStep step_;
};

}  // namespace mitori::world
