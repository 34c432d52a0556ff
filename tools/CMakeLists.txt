# The `mitori` command-line tool: verbs in a library (tested directly), a thin main.
find_package(nlohmann_json 3 REQUIRED)
add_library(mitori_cli STATIC
  src/analyze.cpp
  src/live.cpp src/introspect.cpp src/echo.cpp src/rate_window.cpp src/rate.cpp src/pub.cpp
  src/recorded_qos.cpp src/seq_tracker.cpp src/record_sink.cpp src/record.cpp src/play.cpp
  src/bag_info.cpp src/bag_recover.cpp src/bag_cat.cpp
  src/deploy_common.cpp src/deploy_cmd.cpp src/deploy_verify.cpp src/host_network.cpp
  src/child_process.cpp src/restart_backoff.cpp src/service_log.cpp src/supervisor.cpp src/launch.cpp
  src/outcome.cpp)
target_include_directories(mitori_cli PUBLIC src)
target_link_libraries(mitori_cli PUBLIC mitori::contact mitori::mesh mitori::mcap mitori::dyntype mitori::deploy
                      CLI11::CLI11 PRIVATE mitori::bridge nlohmann_json::nlohmann_json)
mitori_target_defaults(mitori_cli)
# CLI11 (header-only in Debian) and nlohmann/json cost every command's file about ten seconds of
# compiling each: parsed once here instead.
target_precompile_headers(mitori_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
# Where `mitori deploy systemd` points units when it runs from a build tree.
target_compile_definitions(mitori_cli PRIVATE MITORI_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}")

add_executable(mitori src/main.cpp)
target_link_libraries(mitori PRIVATE mitori_cli CLI11::CLI11 mitori::version)
mitori_target_defaults(mitori)
install(TARGETS mitori RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(observation)
add_subdirectory(execution)
add_subdirectory(pictures)
add_subdirectory(parts)
