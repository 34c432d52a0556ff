# The skill executor (thesis chapter 5): its pure core runs one sub-skill as the hybrid
# force/position loop of eq. 5.2 with its end conditions and error checks.
mitori_library(mitori_executor_core ALIAS mitori::executor_core
  SOURCES core/skill_runner.cpp core/session.cpp
  PUBLIC mitori::skill mitori::robot mitori::session)

# The service around it: skill_command in, skill_status and arm_setpoint out, arm/hand state read.
add_executable(mitori-executor src/main.cpp src/executor_node.cpp)
target_link_libraries(mitori-executor PRIVATE mitori::executor_core mitori::cell mitori::bridge mitori::robot mitori::runtime)
mitori_target_defaults(mitori-executor)
install(TARGETS mitori-executor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
