# mitori::cell: the lab cell's shared files, the camera calibration and the cell geometry, as
# typed values with their one loader each. Pure: Eigen, yaml-cpp (private) and where the install
# keeps its files (mitori::qos's locate).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_cell ALIAS mitori::cell
  SOURCES src/yaml_map.cpp src/calibration.cpp src/geometry.cpp src/cell_files.cpp
  PUBLIC mitori::camera Eigen3::Eigen
  PRIVATE mitori::qos yaml-cpp)
target_compile_definitions(mitori_cell PRIVATE MITORI_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
