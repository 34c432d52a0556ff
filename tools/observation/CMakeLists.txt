# The observation pipeline run offline against the world's truth (the services' cores without
# DDS), its scoring, and the command that reports it.
mitori_library(mitori_observation ALIAS mitori::observation
  SOURCES src/offline_run.cpp src/score.cpp src/trajectories_svg.cpp
  PUBLIC mitori::world_core mitori::depth_camera_core mitori::perception_core mitori::task_recognition_core
  PRIVATE mitori::cell)

add_executable(mitori-observation-report src/main.cpp)
target_link_libraries(mitori-observation-report PRIVATE mitori::observation mitori::execution mitori::runtime CLI11::CLI11)
mitori_target_defaults(mitori-observation-report)
install(TARGETS mitori-observation-report RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_link_libraries(mitori-observation-report PRIVATE mitori::version)
