# Perception (thesis 3.1-3.3): its pure core first; the OpenCV/PCL stages and the DDS node follow.
mitori_library(mitori_perception_core ALIAS mitori::perception_core
  SOURCES core/surface_matcher.cpp
  PUBLIC mitori::contact)
