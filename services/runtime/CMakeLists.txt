# mitori::runtime: the lifecycle, flags, logging and health every service shares.
mitori_library(mitori_runtime ALIAS mitori::runtime
  SOURCES src/config.cpp src/logging.cpp src/health.cpp src/runner.cpp
  PUBLIC mitori::mesh spdlog::spdlog
  PRIVATE yaml-cpp CLI11::CLI11)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
