# mitori::mesh: the one C++ layer over the Cyclone DDS C API.
add_library(mitori_mesh STATIC
  src/error.cpp
  src/qos.cpp
  src/status.cpp
  src/participant.cpp
  src/dispatcher.cpp
  src/wait.cpp)
add_library(mitori::mesh ALIAS mitori_mesh)
target_include_directories(mitori_mesh PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mitori_mesh PUBLIC mitori::idl mitori::qos CycloneDDS::ddsc Threads::Threads)
mitori_target_defaults(mitori_mesh)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
