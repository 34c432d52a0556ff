cmake_minimum_required(VERSION 3.25)
project(mitori VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "A DDS service mesh for a robot that learns assembly by watching")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# How much debug information RelWithDebInfo carries. Line tables (1) give backtraces and profiles
# with file:line and cut about a quarter of the build's time against full information (2), which
# only a debugger's look at variables needs: -DMITORI_DEBUG_INFO=2 for that.
set(MITORI_DEBUG_INFO 1 CACHE STRING "Debug information level of RelWithDebInfo builds: 1 line tables, 2 full")
if(NOT MITORI_DEBUG_INFO MATCHES "^[12]$")
  message(FATAL_ERROR "MITORI_DEBUG_INFO = '${MITORI_DEBUG_INFO}': 1 (line tables) or 2 (full)")
endif()
foreach(lang C CXX)
  string(REGEX REPLACE "(^| )-g[0-9]?( |$)" "\\1-g${MITORI_DEBUG_INFO}\\2" CMAKE_${lang}_FLAGS_RELWITHDEBINFO
         "${CMAKE_${lang}_FLAGS_RELWITHDEBINFO}")
endforeach()

option(MITORI_BUILD_TESTS "Build the test suite" ON)
option(MITORI_BUILD_BENCH "Build the benchmarks" ON)
option(MITORI_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(MitoriTargets)
include(MitoriIdl)

find_package(CycloneDDS 0.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Installed binaries find their QoS and deployment files relative to themselves, so an installed
# prefix can be copied to another lab machine; the build tree falls back to the source files.
set(MITORI_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/mitori")
# Every program in one folder, as in an installed tree: `mitori launch` finds the services next
# to itself in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

# The version every program prints with --version: the project's, and the commit the tree was
# configured from (a rebuild without re-running CMake keeps the older one).
find_package(Git QUIET)
set(MITORI_SOURCE_REVISION "")
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${PROJECT_SOURCE_DIR}" describe --always --dirty --abbrev=10
                  OUTPUT_VARIABLE MITORI_SOURCE_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
set(MITORI_VERSION_TEXT "${PROJECT_VERSION}")
if(MITORI_SOURCE_REVISION)
  string(APPEND MITORI_VERSION_TEXT " (git ${MITORI_SOURCE_REVISION})")
endif()
configure_file(cmake/version.hpp.in "${PROJECT_BINARY_DIR}/generated/include/mitori/version.hpp" @ONLY)
add_library(mitori_version INTERFACE)
add_library(mitori::version ALIAS mitori_version)
target_include_directories(mitori_version INTERFACE
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(FILES "${PROJECT_BINARY_DIR}/generated/include/mitori/version.hpp" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mitori)

add_subdirectory(idl)
add_subdirectory(qos)
add_subdirectory(libs)
add_subdirectory(services)
add_subdirectory(tools)
add_subdirectory(deploy)

# The libraries as a CMake package, so lab code outside this tree can use the mesh layer:
#   find_package(mitori) + target_link_libraries(app PRIVATE mitori::mesh)
foreach(lib idl qos dyntype mesh session version runtime)
  set_target_properties(mitori_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()
install(TARGETS mitori_idl mitori_qos mitori_dyntype mitori_mesh mitori_session mitori_version mitori_runtime EXPORT mitoriTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT mitoriTargets NAMESPACE mitori:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mitori)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/mitoriConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/mitoriConfig.cmake" INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mitori)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/mitoriConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/mitoriConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/mitoriConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mitori)

if(MITORI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MITORI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
