// Wrenches and twists as their own types, so that their halves have names and a wrench cannot
// be passed where a twist (or a bare 6-vector in some other order) is meant. Across module
// boundaries mitori passes these, never an Eigen 6-vector: the order of the halves was a
// convention per module before (force first in libs/robot, torque first in the executor), and
// mixing them compiled. Pure: Eigen only.
//
// Neither type knows its frame or reference point; the variable's name says them
// (`contact_wrench_task`, torque about the tool centre point, say), as for poses.
#pragma once

#include <Eigen/Geometry>

#include <array>

namespace mitori::spatial {

struct Wrench {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();

  static Wrench zero() { return {}; }
  static Wrench of(const Eigen::Vector3d& force_n, const Eigen::Vector3d& torque_nm) { return {force_n, torque_nm}; }

  // The same wrench with its torque taken about a point `p` (given from the present reference
  // point, in the same frame): a force through the old point has a moment about the new one.
  Wrench about(const Eigen::Vector3d& p) const { return {force_n, torque_nm - p.cross(force_n)}; }
  // Expressed in frame b, given b_R_a for this wrench's frame a.
  Wrench rotated(const Eigen::Matrix3d& b_R_a) const { return {b_R_a * force_n, b_R_a * torque_nm}; }

  bool all_finite() const { return force_n.allFinite() && torque_nm.allFinite(); }
  bool is_zero() const { return force_n.isZero(0.0) && torque_nm.isZero(0.0); }

  Wrench& operator+=(const Wrench& o) {
    force_n += o.force_n;
    torque_nm += o.torque_nm;
    return *this;
  }
  Wrench& operator-=(const Wrench& o) {
    force_n -= o.force_n;
    torque_nm -= o.torque_nm;
    return *this;
  }
  Wrench& operator*=(double s) {
    force_n *= s;
    torque_nm *= s;
    return *this;
  }
  friend Wrench operator+(Wrench a, const Wrench& b) { return a += b; }
  friend Wrench operator-(Wrench a, const Wrench& b) { return a -= b; }
  friend Wrench operator-(const Wrench& a) { return {-a.force_n, -a.torque_nm}; }
  friend Wrench operator*(double s, Wrench a) { return a *= s; }
  friend Wrench operator*(Wrench a, double s) { return a *= s; }
  bool operator==(const Wrench& o) const { return force_n == o.force_n && torque_nm == o.torque_nm; }
};

struct Twist {
  Eigen::Vector3d angular_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_m_s = Eigen::Vector3d::Zero();

  static Twist zero() { return {}; }
  static Twist of(const Eigen::Vector3d& angular_rad_s, const Eigen::Vector3d& linear_m_s) {
    return {angular_rad_s, linear_m_s};
  }

  bool all_finite() const { return angular_rad_s.allFinite() && linear_m_s.allFinite(); }

  Twist& operator+=(const Twist& o) {
    angular_rad_s += o.angular_rad_s;
    linear_m_s += o.linear_m_s;
    return *this;
  }
  Twist& operator-=(const Twist& o) {
    angular_rad_s -= o.angular_rad_s;
    linear_m_s -= o.linear_m_s;
    return *this;
  }
  Twist& operator*=(double s) {
    angular_rad_s *= s;
    linear_m_s *= s;
    return *this;
  }
  friend Twist operator+(Twist a, const Twist& b) { return a += b; }
  friend Twist operator-(Twist a, const Twist& b) { return a -= b; }
  friend Twist operator*(double s, Twist a) { return a *= s; }
  friend Twist operator*(Twist a, double s) { return a *= s; }
  bool operator==(const Twist& o) const { return angular_rad_s == o.angular_rad_s && linear_m_s == o.linear_m_s; }
};

// Per task-frame axis, rotation about x, y, z and translation along x, y, z kept apart, for the
// hybrid selection of eq. 5.2 (which axes are force-controlled).
template <typename T>
struct AxisPair {
  std::array<T, 3> rotation{};
  std::array<T, 3> translation{};
  bool operator==(const AxisPair&) const = default;
};

}  // namespace mitori::spatial
