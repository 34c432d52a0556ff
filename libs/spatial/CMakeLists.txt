# Wrench and twist types (header only): what every module passes for a 6-D force or velocity.
add_library(mitori_spatial INTERFACE)
add_library(mitori::spatial ALIAS mitori_spatial)
target_include_directories(mitori_spatial INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(mitori_spatial INTERFACE Eigen3::Eigen)
