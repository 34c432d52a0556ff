# The pure core (core/ and include/: no DDS), then the service binary around it (src/).
mitori_library(mitori_frame_monitor_core ALIAS mitori::frame_monitor_core SOURCES core/stream_meter.cpp)

add_executable(mitori-frame-monitor src/main.cpp src/frame_monitor_node.cpp)
target_link_libraries(mitori-frame-monitor PRIVATE mitori::frame_monitor_core mitori::runtime)
mitori_target_defaults(mitori-frame-monitor)
install(TARGETS mitori-frame-monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
