# mitori::deploy: deployment files as plain values, and what they generate per host (the Cyclone
# DDS XML, systemd units). Pure: no DDS, so `mitori deploy check` runs on any machine.
mitori_library(mitori_deploy ALIAS mitori::deploy
  SOURCES src/problem.cpp src/deployment.cpp src/programs.cpp src/yaml_fields.cpp
          src/values.cpp src/readers.cpp src/parse.cpp src/parse_dds.cpp src/parse_service.cpp
          src/cyclone_xml.cpp src/service_command.cpp src/systemd_unit.cpp src/service_configs.cpp
          src/topic_graph.cpp src/shared_files.cpp
  PRIVATE mitori::cell yaml-cpp)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
