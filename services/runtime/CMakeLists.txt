# mitori::runtime: the lifecycle, flags, logging and health every service shares.
add_library(mitori_runtime STATIC
  src/config.cpp
  src/logging.cpp
  src/health.cpp
  src/runner.cpp)
add_library(mitori::runtime ALIAS mitori_runtime)
target_include_directories(mitori_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mitori_runtime
  PUBLIC mitori::mesh spdlog::spdlog
  PRIVATE yaml-cpp CLI11::CLI11)
mitori_target_defaults(mitori_runtime)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
