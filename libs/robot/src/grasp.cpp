#include "mitori/robot/grasp.hpp"

#include <cmath>

namespace mitori::robot {

Eigen::Isometry3d nominal_tcp_T_object(double depth_m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0, 0, depth_m);
  t.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return t;
}

Eigen::Matrix<double, 6, 1> on_task_axes(const Wrench& w, const Eigen::Matrix3d& task_R_hand) {
  Eigen::Matrix<double, 6, 1> out;
  out.head<3>() = task_R_hand * w.tail<3>();
  out.tail<3>() = task_R_hand * w.head<3>();
  return out;
}

}  // namespace mitori::robot
