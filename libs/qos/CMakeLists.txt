# mitori::qos: QoS profiles and the topic catalogue as plain values (no DDS).
add_library(mitori_qos STATIC
  src/policies.cpp
  src/profiles.cpp
  src/catalogue.cpp
  src/locate.cpp
  src/read_file.cpp)
add_library(mitori::qos ALIAS mitori_qos)
target_include_directories(mitori_qos PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mitori_qos PRIVATE yaml-cpp)
target_compile_definitions(mitori_qos PRIVATE
  MITORI_SOURCE_QOS_DIR="${PROJECT_SOURCE_DIR}/qos")
mitori_target_defaults(mitori_qos)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
