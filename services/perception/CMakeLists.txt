# Perception (thesis 3.1-3.3): the pure core (OpenCV only inside segmentation.cpp); the DDS node
# follows.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
mitori_library(mitori_perception_core ALIAS mitori::perception_core
  SOURCES core/surface_matcher.cpp core/segmentation.cpp
  PUBLIC mitori::contact
  PRIVATE opencv_core opencv_imgproc)
