# The arm service (thesis: the PA10 component server): its pure core (the safety checks and the
# cycle, the driver interface with the simulated driver), then its DDS node (src/).
mitori_library(mitori_arm_core ALIAS mitori::arm_core
  SOURCES core/arm_controller.cpp core/arm_session.cpp
  PUBLIC mitori::robot)

add_executable(mitori-arm src/main.cpp src/arm_node.cpp)
target_link_libraries(mitori-arm PRIVATE mitori::arm_core mitori::cell mitori::bridge mitori::actuator_node)
mitori_target_defaults(mitori-arm)
install(TARGETS mitori-arm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
