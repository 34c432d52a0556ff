# The planner (thesis chapter 5): its pure core turns a task model into sub-skill commands.
mitori_library(mitori_planner_core ALIAS mitori::planner_core
  SOURCES core/plan.cpp core/task_input.cpp
  PUBLIC mitori::contact)

# Sub-skill commands to and from the data model: the two ends of skill_command (the planner
# service writes them, the executor reads them back) share one conversion.
add_library(mitori_skill_idl STATIC idl/skill_command_idl.cpp idl/task_model_from_idl.cpp)
add_library(mitori::skill_idl ALIAS mitori_skill_idl)
target_include_directories(mitori_skill_idl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/idl)
target_link_libraries(mitori_skill_idl PUBLIC mitori::planner_core mitori::idl)
mitori_target_defaults(mitori_skill_idl)

# The service: task_model in, skill_plan (latched) and one skill_command at a time out.
add_executable(mitori-planner src/main.cpp src/planner_node.cpp)
target_link_libraries(mitori-planner PRIVATE mitori::skill_idl mitori::runtime)
mitori_target_defaults(mitori-planner)
install(TARGETS mitori-planner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
