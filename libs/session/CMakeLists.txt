# What every service's DDS-free session core shares (header only): the notes a step leaves for
# its node to log.
add_library(mitori_session INTERFACE)
add_library(mitori::session ALIAS mitori_session)
target_include_directories(mitori_session INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
