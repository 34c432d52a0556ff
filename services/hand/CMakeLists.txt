# The hand service (thesis: the finger controller): its pure core (safety checks, grasp and
# release, the driver interface with the simulated driver), then its DDS node (src/).
mitori_library(mitori_hand_core ALIAS mitori::hand_core
  SOURCES core/hand_controller.cpp core/hand_session.cpp
  PUBLIC mitori::robot)

add_executable(mitori-hand src/main.cpp src/hand_node.cpp)
target_link_libraries(mitori-hand PRIVATE mitori::hand_core mitori::bridge mitori::actuator_node)
mitori_target_defaults(mitori-hand)
install(TARGETS mitori-hand RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
