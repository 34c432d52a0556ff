add_library(mitori_frame_source_core STATIC src/synthetic_scene.cpp)
add_library(mitori::frame_source_core ALIAS mitori_frame_source_core)
target_include_directories(mitori_frame_source_core PUBLIC include)
mitori_target_defaults(mitori_frame_source_core)

add_executable(mitori-frame-source src/main.cpp src/frame_source_node.cpp)
target_link_libraries(mitori-frame-source PRIVATE mitori::frame_source_core mitori::runtime)
mitori_target_defaults(mitori-frame-source)
install(TARGETS mitori-frame-source RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
