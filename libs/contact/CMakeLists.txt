# mitori::contact: contact relations and their motion DOFs (thesis chapter 2). Pure: Eigen only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_contact ALIAS mitori::contact
  SOURCES src/cone.cpp src/motion_dofs.cpp src/polyhedron.cpp src/detection.cpp src/transitions.cpp src/solid.cpp
  PUBLIC Eigen3::Eigen)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${MITORI_DATA_INSTALL_DIR}/models FILES_MATCHING PATTERN "*.off")
