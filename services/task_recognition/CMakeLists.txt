# Task recognition (thesis 2, 3.4, 3.5): its pure core first; the DDS node follows.
mitori_library(mitori_task_recognition_core ALIAS mitori::task_recognition_core
  SOURCES core/pose_correction.cpp core/transition_filter.cpp core/task_model.cpp
  PUBLIC mitori::contact)
