// Where the grasped object sits in the hand, and what the hand feels expressed on the task's
// axes: shared by the skill executor (over DDS), the offline execution cell and the world's
// execution mode, so that the three agree on one grasp. Pure: Eigen only.
#pragma once

#include <Eigen/Geometry>

#include "mitori/robot/hand_model.hpp"

namespace mitori::robot {

// The hand points down (its z out of the palm) at an object that stands up: the object's origin
// (the peg's bottom face centre) lies `depth_m` out along the palm axis, its z turned against the
// hand's.
Eigen::Isometry3d nominal_tcp_T_object(double depth_m);

}  // namespace mitori::robot
