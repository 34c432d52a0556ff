#include "mitori/robot/kinematics.hpp"

#include <Eigen/SVD>

#include <cmath>

namespace mitori::robot {

namespace {

Eigen::Isometry3d dh(const DhLink& l, double q) {
  const double t = q + l.theta_offset_rad;
  const double ct = std::cos(t), st = std::sin(t);
  const double ca = std::cos(l.alpha_rad), sa = std::sin(l.alpha_rad);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() << ct, -st * ca, st * sa, l.a_m * ct,  //
      st, ct * ca, -ct * sa, l.a_m * st,            //
      0, sa, ca, l.d_m,                             //
      0, 0, 0, 1;
  return T;
}

}  // namespace

Eigen::Isometry3d forward(const ArmModel& model, const Joints& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kJoints; ++i) T = T * dh(model.links[static_cast<size_t>(i)], q[i]);
  return T * model.flange_T_tool;
}

Jacobian jacobian(const ArmModel& model, const Joints& q) {
  // Joint i turns about the z axis of frame i-1, through its origin.
  std::array<Eigen::Vector3d, kJoints> axis, origin;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kJoints; ++i) {
    axis[static_cast<size_t>(i)] = T.linear().col(2);
    origin[static_cast<size_t>(i)] = T.translation();
    T = T * dh(model.links[static_cast<size_t>(i)], q[i]);
  }
  const Eigen::Vector3d tool = (T * model.flange_T_tool).translation();
  Jacobian J;
  for (int i = 0; i < kJoints; ++i) {
    const auto& z = axis[static_cast<size_t>(i)];
    J.block<3, 1>(0, i) = z.cross(tool - origin[static_cast<size_t>(i)]);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

Twist pose_error(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  Twist e;
  e.head<3>() = to.translation() - from.translation();
  const Eigen::AngleAxisd aa(to.linear() * from.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

IkResult inverse(const ArmModel& model, const Eigen::Isometry3d& target, const Joints& q_start, const IkOptions& o) {
  IkResult r;
  r.q_rad = q_start;
  for (r.iterations = 0; r.iterations <= o.max_iterations; ++r.iterations) {
    const Twist e = pose_error(forward(model, r.q_rad), target);
    r.position_error_m = e.head<3>().norm();
    r.rotation_error_rad = e.tail<3>().norm();
    if (r.position_error_m <= o.position_tolerance_m && r.rotation_error_rad <= o.rotation_tolerance_rad) break;
    if (r.iterations == o.max_iterations) break;
    const Jacobian J = jacobian(model, r.q_rad);
    // Damping only where the arm is near a singularity (smallest singular value below
    // `damping`), so far from one the solution converges quadratically to the tolerance.
    const Eigen::JacobiSVD<Jacobian> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto& sigma = svd.singularValues();
    const double smallest = sigma[5];
    const double lambda2 = smallest >= o.damping ? 0.0 : o.damping * o.damping - smallest * smallest;
    Joints dq = Joints::Zero();
    for (int k = 0; k < 6; ++k)
      dq += svd.matrixV().col(k) * (sigma[k] / (sigma[k] * sigma[k] + lambda2) * svd.matrixU().col(k).dot(e));
    // The spare degree of freedom (the seventh right singular vector spans the null space)
    // pulls toward the preferred posture without moving the tool.
    const Joints null = svd.matrixV().col(6);
    dq += null * (o.nullspace_gain * null.dot(model.preferred_rad - r.q_rad));
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > o.max_step_rad) dq *= o.max_step_rad / biggest;
    // Kept inside the joint limits: the other joints (and the spare one) make up for a joint
    // held at its limit in the next iterations.
    r.q_rad = (r.q_rad + dq).cwiseMax(model.limits.lower_rad).cwiseMin(model.limits.upper_rad);
  }
  r.converged = r.position_error_m <= o.position_tolerance_m && r.rotation_error_rad <= o.rotation_tolerance_rad &&
                model.within_limits(r.q_rad);
  return r;
}

}  // namespace mitori::robot
