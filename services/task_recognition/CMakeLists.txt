# Task recognition (thesis 2, 3.4, 3.5): its pure core first; the DDS node follows.
mitori_library(mitori_task_recognition_core ALIAS mitori::task_recognition_core
  SOURCES core/pose_correction.cpp core/transition_filter.cpp core/task_model.cpp core/recognizer.cpp core/session.cpp
  PUBLIC mitori::contact mitori::parts mitori::session)

# The service around it: object poses in, contact states and the task model out.
add_executable(mitori-task-recognition src/main.cpp src/task_recognition_node.cpp)
target_link_libraries(mitori-task-recognition PRIVATE mitori::task_recognition_core mitori::bridge mitori::runtime)
mitori_target_defaults(mitori-task-recognition)
install(TARGETS mitori-task-recognition RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
