# The pure core (core/ and include/: no DDS), then the service binary around it (src/).
mitori_library(mitori_frame_source_core ALIAS mitori::frame_source_core SOURCES core/synthetic_scene.cpp)

add_executable(mitori-frame-source src/main.cpp src/frame_source_node.cpp)
target_link_libraries(mitori-frame-source PRIVATE mitori::frame_source_core mitori::runtime)
mitori_target_defaults(mitori-frame-source)
install(TARGETS mitori-frame-source RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
