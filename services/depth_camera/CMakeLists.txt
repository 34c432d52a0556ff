# The depth camera: its pure core (core/ and include/: no DDS), in two libraries: the simulated
# sensor (the depth renderer of the CAD models and the stereo measurement model; Eigen only, no
# OpenCV) and the playback of a real sensor's recorded images (OpenCV private to its .cpp files,
# the intrinsics file read by mitori::cell); then the service around them (src/), which publishes depth_frames.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
mitori_library(mitori_depth_camera_core ALIAS mitori::depth_camera_core
  SOURCES core/shapes.cpp core/depth_renderer.cpp core/stereo_noise.cpp
  PUBLIC mitori::contact mitori::camera Eigen3::Eigen)
mitori_library(mitori_depth_camera_folder ALIAS mitori::depth_camera_folder
  SOURCES core/image_folder.cpp core/intrinsics_file.cpp
  PUBLIC mitori::depth_camera_core
  PRIVATE opencv_core opencv_imgcodecs mitori::cell)

add_executable(mitori-depth-camera src/main.cpp src/depth_camera_node.cpp)
target_link_libraries(mitori-depth-camera PRIVATE mitori::depth_camera_core mitori::depth_camera_folder mitori::cell mitori::bridge mitori::runtime)
mitori_target_defaults(mitori-depth-camera)
install(TARGETS mitori-depth-camera RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
