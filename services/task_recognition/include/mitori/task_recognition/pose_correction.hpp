// Vision error correction by the contact relation (thesis 3.4): the measured pose of the
// grasped object is moved, as little as possible, until every contact element of the relation
// holds exactly. Each element gives one residual (eq. 3.3, 3.5, 3.7), linearised in a small
// motion q = [T; r] of the object (3.8-3.11); the stacked rows are solved in the least-squares
// sense by SVD (3.12-3.14), whose pseudo-inverse leaves the directions no contact constrains
// as measured; and the step is repeated until it vanishes. Pure: Eigen and libs/contact.
#pragma once

#include <Eigen/Geometry>

#include "mitori/contact/detection.hpp"
#include "mitori/contact/polyhedron.hpp"

namespace mitori::task_recognition {

struct CorrectionOptions {
  int max_iterations = 20;
  double step_tolerance = 1e-10;  // |q| (m and rad) below which the solution stands
  // A step that lowers the residual's rms by less than this share of it ends the correction.
  double min_improvement = 0.01;
  // A direction of the object's motion counts as constrained by the contacts when a unit
  // motion along it (1 m, or 1 rad times the object's size) changes the elements' residuals by
  // at least this much together: one element whose normal lies within about 80 degrees of it.
  // Below it are the directions no element pins, and those that elements pin only through
  // vision's error: a peg's side faces tilted a degree off the hole's walls (each a 0.02 share
  // of its depth) would otherwise "fix" how deep it is, and a fit with clearance, whose
  // elements cannot all hold at once, would then slide it along the hole by centimetres.
  // The correction leaves such directions as measured.
  double min_constraint = 0.15;
};

struct PoseCorrection {
  Eigen::Isometry3d world_T_grasped = Eigen::Isometry3d::Identity();
  int iterations = 0;
  int rank = 0;               // contact-constrained directions of the object's motion (<= 6)
  double rms_before_m = 0.0;  // residual of the relation's elements at the measured pose
  double rms_after_m = 0.0;
  bool converged = false;
};

// One contact element as a residual of the grasped object's pose: what must be zero, and its
// derivative with respect to q = [T; r]: a translation T and a rotation vector r about the
// point `pivot` (world coordinates), x -> R (x - pivot) + pivot + T (eq. 3.1 for small angles).
// The correction turns the object about its contacts' centroid, so that straightening a tilt
// does not also carry it sideways, along directions no contact constrains.
struct ContactResidual {
  double value = 0.0;
  Eigen::Matrix<double, 1, 6> row = Eigen::Matrix<double, 1, 6>::Zero();
};

// The residual of one detected contact with the grasped object at `world_T_grasped`; the
// features are the ones detection found (vertex, face or edge indices of either model).
ContactResidual contact_residual(const contact::DetectedContact& contact, const contact::Polyhedron& grasped,
                                 const Eigen::Isometry3d& world_T_grasped, const contact::Polyhedron& environment,
                                 const Eigen::Isometry3d& world_T_environment,
                                 const Eigen::Vector3d& pivot = Eigen::Vector3d::Zero());

// Corrects the measured pose so that `relation` holds. A singular contact (a vertex on a
// vertex or an edge) is a choice of alternatives: of each singular group only the element that
// is closest to holding takes part.
PoseCorrection correct_pose(const contact::ContactRelation& relation, const contact::Polyhedron& grasped,
                            const Eigen::Isometry3d& measured_world_T_grasped, const contact::Polyhedron& environment,
                            const Eigen::Isometry3d& world_T_environment, const CorrectionOptions& options = {});

}  // namespace mitori::task_recognition
