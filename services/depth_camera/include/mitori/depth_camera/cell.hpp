// Where the thesis cell's depth camera stands by default: above and in front of the holed
// block, 0.73 m from it, in the middle of the sensor's 0.51-1.01 m range. The camera service
// renders from here and perception back-projects from here; a real cell's calibration goes in
// both services' configs.
#pragma once

#include <Eigen/Core>

namespace mitori::depth_camera {

inline const Eigen::Vector3d kDefaultEye{0.0, -0.42, 0.62};
inline const Eigen::Vector3d kDefaultTarget{0.0, 0.0, 0.04};

}  // namespace mitori::depth_camera
