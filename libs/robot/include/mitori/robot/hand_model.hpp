// A multi-finger hand as numbers: where each finger's base sits in the hand frame, its three
// flexion joints and link lengths, and the fingertip frames its 6-axis force/torque sensors
// measure in. The world expresses what each fingertip feels in that frame and the skill
// executor sums the fingertips back into one wrench on the grasped object with the same model.
// Pure: Eigen only.
//
// Hand frame: the arm's tool centre point (the grasp centre between the fingertips), z along the
// arm's flange axis pointing out of the palm, x across the palm. Each finger flexes about its
// base's y axis; with all joints at 0 it points along the hand's z. Fingertip frame: origin at
// the tip, z out of the finger's last link.
// The right hand has 4 fingers (two opposed pairs across x), the left 3 (one opposing two), as
// in the thesis's robot.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "mitori/spatial/spatial.hpp"

namespace mitori::robot {

inline constexpr int kFingerJoints = 3;
using FingerJoints = std::array<double, kFingerJoints>;
using spatial::Wrench;

struct FingerModel {
  Eigen::Isometry3d hand_T_base = Eigen::Isometry3d::Identity();
  std::array<double, kFingerJoints> link_m{};
};

struct HandModel {
  std::string name;
  std::vector<FingerModel> fingers;
  double lower_rad = 0.0;  // every finger joint: open
  double upper_rad = 1.6;  // closed
  double velocity_rad_s = 2.0;
  double acceleration_rad_s2 = 40.0;
  double max_grasp_force_n = 40.0;
  FingerJoints open_rad{};    // released
  FingerJoints closed_rad{};  // where a grasp closes to when nothing is in the way

  static HandModel right();
  static HandModel left();

  Eigen::Isometry3d hand_T_fingertip(size_t finger, const FingerJoints& q_rad) const;
  bool within_limits(const FingerJoints& q_rad) const;
};

// The wrench of all fingertips on the object, at the hand frame's origin in the hand frame,
// from each fingertip's sensor reading in its own frame.
Wrench sum_fingertips(const HandModel& hand, const std::vector<FingerJoints>& q_rad,
                      const std::vector<Wrench>& fingertip_wrenches);

// One wrench at the hand origin (hand frame) shared out among the fingertips, each in its
// fingertip frame, so that sum_fingertips gives it back exactly: equal forces, and the torque
// those forces do not make shared equally.
std::vector<Wrench> share_among_fingertips(const HandModel& hand, const std::vector<FingerJoints>& q_rad,
                                           const Wrench& hand_wrench);

}  // namespace mitori::robot
