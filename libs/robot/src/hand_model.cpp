#include "mitori/robot/hand_model.hpp"

#include <cmath>

namespace mitori::robot {

namespace {

// A finger whose base is `offset_x_m` across the palm, `offset_y_m` along it and 60 mm behind
// the grasp centre, turned so that flexing closes it toward the hand's z axis.
FingerModel finger(double offset_x_m, double offset_y_m) {
  FingerModel f;
  f.hand_T_base.translation() = Eigen::Vector3d(offset_x_m, offset_y_m, -0.06);
  // Flexion about the base's y turns the finger toward -x of its base: face it to the centre.
  if (offset_x_m < 0) f.hand_T_base.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f.link_m = {0.040, 0.030, 0.025};
  return f;
}

HandModel common(std::string name) {
  HandModel h;
  h.name = std::move(name);
  h.open_rad = {0.0, 0.0, 0.0};
  h.closed_rad = {0.9, 0.9, 0.6};
  return h;
}

}  // namespace

HandModel HandModel::right() {
  HandModel h = common("right, 4 fingers");
  h.fingers = {finger(0.045, 0.012), finger(0.045, -0.012), finger(-0.045, 0.012), finger(-0.045, -0.012)};
  return h;
}

HandModel HandModel::left() {
  HandModel h = common("left, 3 fingers");
  h.fingers = {finger(0.045, 0.0), finger(-0.045, 0.015), finger(-0.045, -0.015)};
  return h;
}

Eigen::Isometry3d HandModel::hand_T_fingertip(size_t i, const FingerJoints& q) const {
  const FingerModel& f = fingers.at(i);
  Eigen::Isometry3d T = f.hand_T_base;
  for (int j = 0; j < kFingerJoints; ++j) {
    T.rotate(Eigen::AngleAxisd(-q[static_cast<size_t>(j)], Eigen::Vector3d::UnitY()));
    T.translate(Eigen::Vector3d(0, 0, f.link_m[static_cast<size_t>(j)]));
  }
  return T;
}

bool HandModel::within_limits(const FingerJoints& q) const {
  for (const double v : q)
    if (!std::isfinite(v) || v < lower_rad || v > upper_rad) return false;
  return true;
}

Wrench sum_fingertips(const HandModel& hand, const std::vector<FingerJoints>& q, const std::vector<Wrench>& w) {
  Wrench total;
  for (size_t i = 0; i < hand.fingers.size() && i < q.size() && i < w.size(); ++i) {
    const Eigen::Isometry3d T = hand.hand_T_fingertip(i, q[i]);
    // In the hand frame, its torque about the hand's origin, where the tip is at T's translation.
    total += w[i].rotated(T.linear()).about(-T.translation());
  }
  return total;
}

std::vector<Wrench> share_among_fingertips(const HandModel& hand, const std::vector<FingerJoints>& q,
                                           const Wrench& hand_wrench) {
  const size_t n = hand.fingers.size();
  std::vector<Eigen::Isometry3d> tips(n);
  const Eigen::Vector3d f = hand_wrench.force_n / static_cast<double>(n);
  Eigen::Vector3d torque_left = hand_wrench.torque_nm;
  for (size_t i = 0; i < n; ++i) {
    tips[i] = hand.hand_T_fingertip(i, q.at(i));
    torque_left -= tips[i].translation().cross(f);
  }
  std::vector<Wrench> out(n);
  for (size_t i = 0; i < n; ++i) {
    out[i] = Wrench::of(f, torque_left / static_cast<double>(n)).rotated(tips[i].linear().transpose());
  }
  return out;
}

}  // namespace mitori::robot
