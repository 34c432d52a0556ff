# mitori::camera: the pinhole model of a depth camera (where it stands is the cell's calibration),
# shared by the camera service (renders) and perception (back-projects). Pure: Eigen only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_camera ALIAS mitori::camera
  SOURCES src/pinhole.cpp
  PUBLIC Eigen3::Eigen)
