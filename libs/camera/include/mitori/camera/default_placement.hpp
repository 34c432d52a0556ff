// Where the thesis's depth camera stands by default: above, in front of and to the side of
// the holed block, 0.70 m from it, in the middle of the sensor's 0.51-1.01 m range. From a
// corner it sees three faces of each box-shaped part, so that no motion along a face is left
// unconstrained for the template matcher (seen square on, a box's sideways position rests on
// the few grazing points of its hole walls and drifts by millimetres). The camera service
// renders from here and perception back-projects from here; a real cell's calibration goes in
// both services' configs.
#pragma once

#include <Eigen/Core>

namespace mitori::camera {

inline const Eigen::Vector3d kDefaultEye{0.22, -0.36, 0.60};
inline const Eigen::Vector3d kDefaultTarget{0.0, 0.0, 0.04};

}  // namespace mitori::camera
