# mitori::qos: QoS profiles and the topic catalogue as plain values (no DDS).
mitori_library(mitori_qos ALIAS mitori::qos
  SOURCES src/policies.cpp src/policy_table.cpp src/profiles.cpp src/catalogue.cpp src/locate.cpp src/read_file.cpp
  PRIVATE yaml-cpp)
target_compile_definitions(mitori_qos PRIVATE MITORI_SOURCE_QOS_DIR="${PROJECT_SOURCE_DIR}/qos")
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
