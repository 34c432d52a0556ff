// Vectors, quaternions, poses and wrenches between the data model and Eigen / libs/spatial, and the check a pose from the network
// must pass before anything uses it (a NaN or a non-unit quaternion is rejected, not repaired).
#pragma once

#include <Eigen/Geometry>

#include <cmath>
#include <optional>
#include <string>

#include "mitori/idl/common.h"
#include "mitori/spatial/spatial.hpp"

namespace mitori::bridge {

inline mitori_common_Vec3 to_idl(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d from_idl(const mitori_common_Vec3& v) { return {v.x, v.y, v.z}; }

inline mitori_common_Wrench to_idl(const spatial::Wrench& w) { return {to_idl(w.force_n), to_idl(w.torque_nm)}; }
inline spatial::Wrench from_idl(const mitori_common_Wrench& w) { return {from_idl(w.force_n), from_idl(w.torque_nm)}; }

inline mitori_common_Quaternion to_idl(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
// As sent, not normalised: a command's check must see a sender's non-unit quaternion.
inline Eigen::Quaterniond from_idl(const mitori_common_Quaternion& q) { return {q.w, q.x, q.y, q.z}; }

inline mitori_common_Pose to_idl(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  return {to_idl(pose.translation()), {q.w(), q.x(), q.y(), q.z()}};
}

inline Eigen::Isometry3d from_idl(const mitori_common_Pose& p) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z)
                     .normalized()
                     .toRotationMatrix();
  out.translation() = from_idl(p.position_m);
  return out;
}

// Why a pose received from the network cannot be used, or nothing. A quaternion off unit
// length by more than `tolerance` is a sender's bug, not rounding.
inline std::optional<std::string> pose_problem(const mitori_common_Pose& p, double tolerance = 1e-3) {
  const double values[] = {p.position_m.x,  p.position_m.y,  p.position_m.z, p.orientation.w,
                           p.orientation.x, p.orientation.y, p.orientation.z};
  for (const double v : values)
    if (!std::isfinite(v)) return std::string("a non-finite value");
  const double norm = std::sqrt(p.orientation.w * p.orientation.w + p.orientation.x * p.orientation.x +
                                p.orientation.y * p.orientation.y + p.orientation.z * p.orientation.z);
  if (std::abs(norm - 1.0) > tolerance) return "a quaternion of length " + std::to_string(norm) + ", not 1";
  return std::nullopt;
}

}  // namespace mitori::bridge
