# mitori::mesh: the one C++ layer over the Cyclone DDS C API.
mitori_library(mitori_mesh ALIAS mitori::mesh
  SOURCES src/error.cpp src/qos.cpp src/status.cpp src/participant.cpp src/dispatcher.cpp
          src/wait.cpp src/discovery.cpp src/dynamic.cpp
  PUBLIC mitori::idl mitori::qos mitori::dyntype CycloneDDS::ddsc Threads::Threads)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
