# The planner (thesis chapter 5): its pure core turns a task model into sub-skill commands.
mitori_library(mitori_planner_core ALIAS mitori::planner_core
  SOURCES core/plan.cpp core/task_input.cpp core/session.cpp
  PUBLIC mitori::contact mitori::skill mitori::session)

# The service: task_model in, skill_plan (latched) and one skill_command at a time out.
add_executable(mitori-planner src/main.cpp src/planner_node.cpp)
target_link_libraries(mitori-planner PRIVATE mitori::planner_core mitori::bridge mitori::runtime)
mitori_target_defaults(mitori-planner)
install(TARGETS mitori-planner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
