# mitori::contact: contact relations and their motion DOFs (thesis chapter 2). Pure: Eigen only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_contact ALIAS mitori::contact
  SOURCES src/cone.cpp src/motion_dofs.cpp
  PUBLIC Eigen3::Eigen)
