# The mitori data model: one IDL file per domain, compiled once into mitori::idl.
mitori_idl_library(mitori_idl ALIAS mitori::idl FILES
  common.idl
  sensing.idl
  perception.idl
  task.idl
  skill.idl
  control.idl
  system.idl
  bench.idl
  playback.idl
  sim.idl)

target_include_directories(mitori_idl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(FILES common.idl sensing.idl perception.idl task.idl skill.idl control.idl system.idl playback.idl sim.idl
        DESTINATION ${MITORI_DATA_INSTALL_DIR}/idl)
install(DIRECTORY include/ ${CMAKE_CURRENT_BINARY_DIR}/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
