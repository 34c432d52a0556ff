#include "mitori/robot/grasp.hpp"

#include <cmath>

namespace mitori::robot {

Eigen::Isometry3d nominal_tcp_T_object(double depth_m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0, 0, depth_m);
  t.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return t;
}

}  // namespace mitori::robot
