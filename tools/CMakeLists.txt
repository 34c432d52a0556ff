# The `mitori` command-line tool: verbs in a library (tested directly), a thin main.
find_package(nlohmann_json 3 REQUIRED)
add_library(mitori_cli STATIC src/analyze.cpp)
target_include_directories(mitori_cli PUBLIC src)
target_link_libraries(mitori_cli PUBLIC mitori::contact PRIVATE nlohmann_json::nlohmann_json)
mitori_target_defaults(mitori_cli)

add_executable(mitori src/main.cpp)
target_link_libraries(mitori PRIVATE mitori_cli CLI11::CLI11)
mitori_target_defaults(mitori)
install(TARGETS mitori RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
