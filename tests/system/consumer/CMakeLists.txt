# A program outside the mitori tree, built against an installed mitori (install test).
cmake_minimum_required(VERSION 3.25)
project(mitori_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mitori REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mitori::mesh)
