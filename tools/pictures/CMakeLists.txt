# mitori-run-pictures: depth frames and the peg's paths of a live run, as files. OpenCV's
# headers stay in this one file.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_executable(mitori-run-pictures run_pictures.cpp)
target_include_directories(mitori-run-pictures SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(mitori-run-pictures PRIVATE mitori::mesh mitori::world_core mitori::bridge mitori::runtime CLI11::CLI11
                      opencv_core opencv_imgcodecs)
mitori_target_defaults(mitori-run-pictures)
install(TARGETS mitori-run-pictures RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_link_libraries(mitori-run-pictures PRIVATE mitori::version)
