# mitori::dyntype: DDS data types described at run time, OMG IDL in and out, XCDR1/XCDR2 to and
# from JSON. Pure C++ (no DDS headers): `mitori bag` uses it where no mesh runs.
find_package(nlohmann_json 3 REQUIRED)
mitori_library(mitori_dyntype ALIAS mitori::dyntype
  SOURCES src/type.cpp src/idl_writer.cpp src/idl_parser.cpp src/cdr_decode.cpp src/cdr_encode.cpp
          src/select.cpp
  PUBLIC nlohmann_json::nlohmann_json)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
