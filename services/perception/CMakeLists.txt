# Perception (thesis 3.1-3.3): the pure core (OpenCV only inside segmentation.cpp), then the DDS
# node (src/).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
mitori_library(mitori_perception_core ALIAS mitori::perception_core
  SOURCES core/surface_matcher.cpp core/free_space.cpp core/segmentation.cpp core/object_tracker.cpp
    core/frame_perception.cpp core/separation.cpp core/point_clusters.cpp core/worker_pool.cpp
  PUBLIC mitori::contact mitori::camera
  PRIVATE opencv_core opencv_imgproc Threads::Threads)

# The service: depth_frames in, object_poses out.
add_executable(mitori-perception src/main.cpp src/perception_node.cpp)
target_link_libraries(mitori-perception PRIVATE mitori::perception_core mitori::cell mitori::bridge mitori::runtime)
mitori_target_defaults(mitori-perception)
install(TARGETS mitori-perception RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
