// Forward and inverse kinematics of an ArmModel. Pure: Eigen only.
//
// Inverse kinematics is iterative (damped least squares from a start posture, the arm's current
// one in the control loop), because a 7-joint arm has a one-dimensional family of solutions for
// each tool pose: the spare motion is spent in the Jacobian's null space pulling the joints
// toward the model's preferred posture and away from their limits, so the same target reached
// from nearby postures gives nearby solutions (no elbow flips between cycles).
#pragma once

#include <Eigen/Geometry>

#include "mitori/robot/arm_model.hpp"

namespace mitori::robot {

using Jacobian = Eigen::Matrix<double, 6, kJoints>;
using Twist = Eigen::Matrix<double, 6, 1>;  // translation, then rotation (base frame)

// The tool centre point in the base frame.
Eigen::Isometry3d forward(const ArmModel& model, const Joints& q_rad);

// The geometric Jacobian of the tool centre point in the base frame: rows are linear velocity
// (x, y, z) then angular velocity.
Jacobian jacobian(const ArmModel& model, const Joints& q_rad);

// The error that takes `from` to `to`: position difference and the rotation vector of
// to.R * from.R^T, both in the base frame.
Twist pose_error(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to);

struct IkOptions {
  int max_iterations = 50;
  double position_tolerance_m = 1e-6;
  double rotation_tolerance_rad = 1e-6;
  double damping = 0.02;        // lambda of the damped least squares, near singularities
  double max_step_rad = 0.2;    // per iteration, so an iteration never jumps across a branch
  double nullspace_gain = 0.2;  // pull toward the preferred posture, per iteration
};

struct IkResult {
  Joints q_rad = Joints::Zero();
  bool converged = false;  // within tolerance and within the joint limits
  double position_error_m = 0;
  double rotation_error_rad = 0;
  int iterations = 0;
};

IkResult inverse(const ArmModel& model, const Eigen::Isometry3d& base_T_tool, const Joints& q_start_rad,
                 const IkOptions& options = {});

}  // namespace mitori::robot
