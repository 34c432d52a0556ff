# mitori::runtime: the lifecycle, flags, logging and health every service shares.
# libsystemd for sd_notify: readiness and the watchdog of the services' systemd units.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
mitori_library(mitori_runtime ALIAS mitori::runtime
  SOURCES src/config.cpp src/logging.cpp src/health.cpp src/runner.cpp src/systemd_notify.cpp src/data_files.cpp
          src/rejection_log.cpp src/retried_setup.cpp
  PUBLIC mitori::mesh mitori::session spdlog::spdlog
  PRIVATE yaml-cpp CLI11::CLI11 mitori::version PkgConfig::LIBSYSTEMD)
target_compile_definitions(mitori_runtime PRIVATE MITORI_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_subdirectory(actuator)  # what the arm and hand nodes share, over the runtime
