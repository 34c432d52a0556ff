#include "mitori/robot/arm_model.hpp"

#include <cmath>
#include <numbers>

namespace mitori::robot {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Joints degrees(std::array<double, kJoints> values) {
  Joints q;
  for (int i = 0; i < kJoints; ++i) q[i] = values[static_cast<size_t>(i)] * kDeg;
  return q;
}

}  // namespace

ArmModel ArmModel::pa10(double tool_length_m) {
  ArmModel m;
  m.name = "PA10-7C";
  const double h = std::numbers::pi / 2;
  m.links = {{{0.317, 0, -h, 0},
              {0, 0, h, 0},
              {0.450, 0, -h, 0},
              {0, 0, h, 0},
              {0.480, 0, -h, 0},
              {0, 0, h, 0},
              {0.070, 0, 0, 0}}};
  m.limits.upper_rad = degrees({177, 91, 174, 137, 255, 165, 255});
  m.limits.lower_rad = -m.limits.upper_rad;
  m.limits.velocity_rad_s = degrees({57, 57, 114, 114, 360, 360, 360});
  m.limits.acceleration_rad_s2 << 4, 4, 4, 4, 8, 8, 8;
  m.flange_T_tool.translation() = Eigen::Vector3d(0, 0, tool_length_m);
  // Reach: the links' lengths from the shoulder, less 2 cm so a target at the boundary still
  // leaves the elbow a little bend (a straight arm is a singular one).
  m.workspace.reach_m = 0.450 + 0.480 + 0.070 + tool_length_m - 0.02;
  m.workspace.floor_z_m = 0.0;
  // Shoulder forward, elbow bent, wrist pointing the tool down: the tool over the table in
  // front of the arm, away from every joint limit.
  m.preferred_rad = degrees({0, 40, 0, 90, 0, 50, 0});
  return m;
}

Eigen::Vector3d ArmModel::shoulder_m() const { return Eigen::Vector3d(0, 0, links[0].d_m); }

bool ArmModel::in_workspace(const Eigen::Vector3d& p) const {
  return p.allFinite() && (p - shoulder_m()).norm() <= workspace.reach_m && p.z() >= workspace.floor_z_m;
}

bool ArmModel::within_limits(const Joints& q) const {
  return q.allFinite() && (q.array() >= limits.lower_rad.array()).all() &&
         (q.array() <= limits.upper_rad.array()).all();
}

std::string ArmModel::problem() const {
  for (int i = 0; i < kJoints; ++i) {
    const std::string joint = "joint " + std::to_string(i + 1) + ": ";
    if (!(limits.lower_rad[i] < limits.upper_rad[i])) return joint + "lower limit not below upper limit";
    if (!(limits.velocity_rad_s[i] > 0)) return joint + "velocity limit must be positive";
    if (!(limits.acceleration_rad_s2[i] > 0)) return joint + "acceleration limit must be positive";
    if (!(preferred_rad[i] >= limits.lower_rad[i] && preferred_rad[i] <= limits.upper_rad[i]))
      return joint + "preferred posture outside the limits";
  }
  if (!flange_T_tool.matrix().allFinite()) return "tool transform not finite";
  if (!(workspace.reach_m > 0)) return "workspace reach must be positive";
  return {};
}

}  // namespace mitori::robot
