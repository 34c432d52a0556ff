# mitori::robot: the arm's kinematic model, forward and inverse kinematics with redundancy
# resolution, and joint limits (thesis chapter 4: the PA10). Pure: Eigen only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_robot ALIAS mitori::robot
  SOURCES src/arm_model.cpp src/kinematics.cpp src/joint_motion.cpp src/setpoint_guard.cpp src/hand_model.cpp src/grasp.cpp
  PUBLIC Eigen3::Eigen mitori::spatial)
