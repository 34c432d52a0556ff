# The simulated depth camera: its pure core (core/ and include/: no DDS, no
# OpenCV): the depth renderer of the CAD models and the stereo measurement model; then the
# service around it (src/), which renders world_truth into depth_frames.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_depth_camera_core ALIAS mitori::depth_camera_core
  SOURCES core/camera.cpp core/shapes.cpp core/depth_renderer.cpp core/stereo_noise.cpp
  PUBLIC mitori::contact Eigen3::Eigen)

add_executable(mitori-depth-camera src/main.cpp src/depth_camera_node.cpp)
target_link_libraries(mitori-depth-camera PRIVATE mitori::depth_camera_core mitori::runtime)
mitori_target_defaults(mitori-depth-camera)
install(TARGETS mitori-depth-camera RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
