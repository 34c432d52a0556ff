# The execution experiment offline: the simulated cell (arm controller, hand, contact physics),
# plans run by the executor's core, the position-only baseline, and the command that scores them.
mitori_library(mitori_execution ALIAS mitori::execution
  SOURCES src/offline_cell.cpp src/execution_run.cpp
  PUBLIC mitori::arm_core mitori::executor_core mitori::planner_core mitori::world_core mitori::task_recognition_core)

add_executable(mitori-execution-report src/main.cpp)
target_link_libraries(mitori-execution-report PRIVATE mitori::execution mitori::observation mitori::runtime CLI11::CLI11)
mitori_target_defaults(mitori-execution-report)
install(TARGETS mitori-execution-report RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_link_libraries(mitori-execution-report PRIVATE mitori::version)
