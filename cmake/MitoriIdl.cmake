# mitori_idl_library(<target> ALIAS <alias> FILES <idl>...)
#
# Runs idlc on each file and compiles the generated C into one static library, so the types are
# compiled once (idlc_generate from CycloneDDS makes an INTERFACE target whose sources every
# consumer compiles again). Headers land in <build>/include/mitori/idl/<name>.h; an IDL
# `#include "common.idl"` becomes `#include "common.h"`, which resolves in the same folder.
# Extensibility is pinned to final: idlc warns that its default may change, and final keeps the
# wire format XCDR1, which other vendors' tools in a lab can read.
function(mitori_idl_library target)
  cmake_parse_arguments(ARG "" "ALIAS" "FILES" ${ARGN})
  find_program(MITORI_IDLC idlc REQUIRED)
  set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/include/mitori/idl")
  file(MAKE_DIRECTORY "${out_dir}")
  set(generated "")
  foreach(idl ${ARG_FILES})
    get_filename_component(idl_abs "${idl}" ABSOLUTE)
    get_filename_component(name "${idl}" NAME_WE)
    set(outputs "${out_dir}/${name}.c" "${out_dir}/${name}.h")
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${MITORI_IDLC} -x final -Wno-implicit-extensibility
              -I "${CMAKE_CURRENT_SOURCE_DIR}" -o "${out_dir}" "${idl_abs}"
      DEPENDS "${idl_abs}" ${ARG_FILES}
      COMMENT "idlc ${name}.idl"
      VERBATIM)
    list(APPEND generated ${outputs})
  endforeach()
  add_library(${target} STATIC ${generated})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE C)
  target_include_directories(${target} SYSTEM PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC CycloneDDS::ddsc)
  if(ARG_ALIAS)
    add_library(${ARG_ALIAS} ALIAS ${target})
  endif()
endfunction()
