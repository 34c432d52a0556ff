// Motion DOFs of a contact relation (thesis 2.3-2.5, Tables 2.1-2.3, eq. 2.15).
//
// Twist convention (ARCHITECTURE.md): T = (T0, T1), T0 = (t1, t2, t3) the rotation part and
// T1 = (t4, t5, t6) the translation part, moments about the world origin. A vertex-face row is
// a = [p x n, n], so a . T = (p x n) . T0 + n . T1 >= 0 is the contact kept or broken, never
// penetrated (eq. 2.4); a face-vertex row is -a (2.5); an edge-edge row is [p x n, n] with n
// pointing toward the grasped object (2.6).
//
// Independence of the world frame: the rows are re-expressed about the centroid of the contact
// points and their moment parts divided by the spread of the points (or 1 m for a single
// point). That is an invertible change of twist coordinates (the adjoint of a translation and
// a scaling), so no count changes, and the numbers the tolerance sees no longer depend on
// where the world origin is or on the scene's size.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "mitori/contact/cone.hpp"

namespace mitori::contact {

enum class ContactType { kVertexFace, kFaceVertex, kEdgeEdge };

// One elementary contact, in world coordinates (metres).
//   vertex-face: `normal` is the environment face's outward normal;
//   face-vertex: `normal` is the grasped object's face outward normal;
//   edge-edge:   `normal` is e1 x e2 (normalised), pointing toward the grasped object.
struct ContactElement {
  ContactType type = ContactType::kVertexFace;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d edge_grasped = Eigen::Vector3d::Zero();      // edge-edge only
  Eigen::Vector3d edge_environment = Eigen::Vector3d::Zero();  // edge-edge only
};

// Why a contact cannot be analysed (zero or non-finite normal, parallel edges, ...), or nothing.
std::optional<std::string> element_problem(const ContactElement& e);

// The 1x6 row of eq. 2.4-2.6 for one element, in world twist coordinates.
Eigen::Matrix<double, 1, 6> twist_row(const ContactElement& e);

struct AxisTypes {
  int type1 = 0;  // rotation both ways possible about these axis directions
  int type2 = 0;  // one way only
  int type3 = 0;  // no rotation possible
  bool operator==(const AxisTypes&) const = default;
};

struct DofCounts {
  int maintaining = 0;
  int detaching = 0;
  int constraining = 0;
  bool operator==(const DofCounts&) const = default;
};

struct MotionAnalysis {
  DofCounts translation;  // Table 2.1, cone of eq. 2.12
  DofCounts motion;       // Table 2.2, all six DOFs, cone of eq. 2.7
  AxisTypes axes;         // Table 2.3, the rotation part of the motion cone
  DofCounts rotation;     // eq. 2.15
  bool operator==(const MotionAnalysis&) const = default;
};

// Analyses a (non-singular) contact relation. Throws std::invalid_argument naming the element
// when one cannot be analysed.
MotionAnalysis analyze_motion(const std::vector<ContactElement>& contacts);

// The rows of a relation in the frame-independent coordinates described above (N x 6).
Eigen::MatrixXd normalized_rows(const std::vector<ContactElement>& contacts);

// Rotation axis types of the motion cone {T : A T >= 0}, A = [A0 | A1] (N x 6).
AxisTypes axis_types(const Eigen::MatrixXd& rows);

// Unit axis directions about which the grasped object can turn both ways (the type 1 axes;
// thesis 5.4.2 takes the rotation sub-skill's axis from them), as the columns of a 3 x k
// matrix, k = axis_types(...).type1.
Eigen::MatrixXd both_way_axes(const std::vector<ContactElement>& contacts);

}  // namespace mitori::contact
