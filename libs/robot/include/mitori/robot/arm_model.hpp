// A serial 7-joint arm as numbers: Denavit-Hartenberg links, joint limits, the tool, and the
// workspace the arm service accepts Cartesian targets in. Pure: Eigen only.
//
// The shipped model is the Mitsubishi PA10-7C (thesis 4.2), standard DH (Craig's "distal"
// convention: T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)), an S-R-S arm:
//   joint  d (m)   a   alpha    range (deg)   max speed (deg/s)
//   S1     0.317   0   -90      +-177         57
//   S2     0       0   +90      +-91          57
//   S3     0.450   0   -90      +-174         114
//   E1     0       0   +90      +-137         114
//   E2     0.480   0   -90      +-255         360
//   W1     0       0   +90      +-165         360
//   W2     0.070   0     0      +-255         360
// Link lengths are the 0.317/0.450/0.480/0.070 variant (OpenHRP3's pa10.main.wrl, ARTE's PA-10
// parameters.m); ranges and speeds are those published with the PA10-7C. The speeds are not
// verified against a Mitsubishi datasheet, and accelerations are not published at all: ours
// (4 rad/s^2 for S1-E1, 8 for the wrist) are chosen to let the thesis's slow assembly moves
// through while keeping a runaway setpoint stream from whipping the arm.
// At q = 0 the arm stands straight up: the flange is 1.317 m above the base.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <string>

namespace mitori::robot {

inline constexpr int kJoints = 7;
using Joints = Eigen::Matrix<double, kJoints, 1>;

struct DhLink {
  double d_m = 0;
  double a_m = 0;
  double alpha_rad = 0;
  double theta_offset_rad = 0;  // added to the joint value
};

struct JointLimits {
  Joints lower_rad;
  Joints upper_rad;
  Joints velocity_rad_s;
  Joints acceleration_rad_s2;
};

// Where a Cartesian target may lie, in the base frame: within `reach_m` of the shoulder (the
// point where S1 and S2 meet) and above `floor_z_m` (the table the base stands on).
struct Workspace {
  double reach_m = 0;
  double floor_z_m = 0;
};

struct ArmModel {
  std::string name;
  std::array<DhLink, kJoints> links;
  JointLimits limits;
  Eigen::Isometry3d flange_T_tool = Eigen::Isometry3d::Identity();  // the tool centre point
  Workspace workspace;
  Joints preferred_rad = Joints::Zero();  // the posture redundancy resolution leans towards

  // The PA10-7C above, with the tool centre point `tool_length_m` along the flange's z axis and
  // the preferred posture an elbow-up stance over the table in front of the arm.
  static ArmModel pa10(double tool_length_m = 0.0);

  Eigen::Vector3d shoulder_m() const;
  bool in_workspace(const Eigen::Vector3d& base_p_tool) const;
  bool within_limits(const Joints& q_rad) const;
  // Empty when the model is sound; otherwise what is wrong (limits inverted, non-positive
  // speeds, a non-finite number).
  std::string problem() const;
};

}  // namespace mitori::robot
