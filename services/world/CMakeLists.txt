# The simulated world (thesis: the Viewer CS motion simulator): its pure core, the physical
# truth of a person's peg-in-hole demonstration; then its DDS node (src/).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
mitori_library(mitori_world_core ALIAS mitori::world_core
  SOURCES core/geometry.cpp core/tremor.cpp core/demonstration.cpp core/truth.cpp core/contact_physics.cpp core/peg_contacts.cpp core/execution_scenario.cpp core/cell_simulation.cpp
  PUBLIC mitori::contact mitori::parts mitori::spatial mitori::robot mitori::session Eigen3::Eigen)

# The services around it: mitori-world plays the demonstration and publishes world_truth;
# mitori-sim-cell is the robot cell of the execution, stepped by the arm.
add_executable(mitori-world src/main.cpp src/world_node.cpp)
target_link_libraries(mitori-world PRIVATE mitori::world_core mitori::cell mitori::bridge mitori::runtime)
mitori_target_defaults(mitori-world)
add_executable(mitori-sim-cell src/sim_cell_main.cpp src/sim_cell_node.cpp)
target_link_libraries(mitori-sim-cell PRIVATE mitori::world_core mitori::cell mitori::bridge mitori::runtime)
mitori_target_defaults(mitori-sim-cell)
install(TARGETS mitori-world mitori-sim-cell RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
