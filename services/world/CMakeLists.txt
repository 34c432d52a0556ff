# The simulated world (thesis: the Viewer CS motion simulator): its pure core, the physical
# truth of a person's peg-in-hole demonstration; then its DDS node (src/).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_world_core ALIAS mitori::world_core
  SOURCES core/geometry.cpp core/tremor.cpp core/demonstration.cpp core/truth.cpp core/contact_physics.cpp core/peg_contacts.cpp core/execution_scenario.cpp
  PUBLIC mitori::contact mitori::spatial Eigen3::Eigen)

# The service around it: plays the demonstration and publishes world_truth.
add_executable(mitori-world src/main.cpp src/world_node.cpp src/cell_node.cpp)
target_link_libraries(mitori-world PRIVATE mitori::world_core mitori::robot mitori::bridge mitori::runtime)
mitori_target_defaults(mitori-world)
install(TARGETS mitori-world RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
