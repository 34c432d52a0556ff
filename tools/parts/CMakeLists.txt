# mitori-parts: the part-pair generator's command line. The verbs in a small library (tested by
# parts_unit_test), a thin main.
add_library(mitori_parts_cli STATIC src/parts_cli.cpp)
target_include_directories(mitori_parts_cli PUBLIC src)
target_link_libraries(mitori_parts_cli PUBLIC mitori::parts)
mitori_target_defaults(mitori_parts_cli)

add_executable(mitori-parts src/main.cpp)
target_link_libraries(mitori-parts PRIVATE mitori_parts_cli CLI11::CLI11 mitori::version)
mitori_target_defaults(mitori-parts)
install(TARGETS mitori-parts RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
