// Finds the contact relation between a grasped and an environment polyhedron in given poses
// (thesis 2.3): vertex-face, face-vertex and non-parallel edge-edge elements. Edge-face and
// face-face contacts come out as several vertex-face / face-vertex elements, and parallel
// edge-edge contacts as the vertex-face / face-vertex elements of their end points (thesis
// footnote to 2.3.1). A convex vertex on a convex vertex or a convex edge is a singular contact
// (2.6.1); its elements are grouped: the motion must respect one of them, not all (2.16-2.17).
#pragma once

#include <Eigen/Geometry>

#include <vector>

#include "mitori/contact/motion_dofs.hpp"
#include "mitori/contact/polyhedron.hpp"

namespace mitori::contact {

struct DetectedContact {
  ContactElement element;        // world coordinates
  int grasped_feature = -1;      // vertex (vertex-face), face (face-vertex) or edge index
  int environment_feature = -1;  // face (vertex-face), vertex (face-vertex) or edge index
  int singular_group = -1;       // >= 0: one of the alternatives of a singular contact
};

struct ContactRelation {
  std::vector<DetectedContact> contacts;
  bool singular() const;
  std::vector<ContactElement> elements() const;
};

// Features closer than `tolerance_m` are in contact. Poses map model to world coordinates.
ContactRelation detect_contacts(const Polyhedron& grasped, const Eigen::Isometry3d& world_T_grasped,
                                const Polyhedron& environment, const Eigen::Isometry3d& world_T_environment,
                                double tolerance_m);

// The analysis of a relation, singular or not (2.19-2.21): the DOFs of the non-singular part
// (for a singular relation, these are the singular maintaining / detaching / constraining
// DOFs), the restricted DOFs (rank of all rows, 2.20) and the true singular maintaining DOFs
// m_s = r - c - d (2.21), in translation and in all motion.
struct RelationAnalysis {
  MotionAnalysis dofs;
  bool singular = false;
  int restricted_translation = 0;
  int restricted_motion = 0;
  int true_singular_maintaining_translation = 0;
  int true_singular_maintaining_motion = 0;
};

RelationAnalysis analyze_relation(const ContactRelation& relation);

}  // namespace mitori::contact
