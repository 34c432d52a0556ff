add_library(mitori_frame_monitor_core STATIC src/stream_meter.cpp)
add_library(mitori::frame_monitor_core ALIAS mitori_frame_monitor_core)
target_include_directories(mitori_frame_monitor_core PUBLIC include)
mitori_target_defaults(mitori_frame_monitor_core)

add_executable(mitori-frame-monitor src/main.cpp src/frame_monitor_node.cpp)
target_link_libraries(mitori-frame-monitor PRIVATE mitori::frame_monitor_core mitori::runtime)
mitori_target_defaults(mitori-frame-monitor)
install(TARGETS mitori-frame-monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
