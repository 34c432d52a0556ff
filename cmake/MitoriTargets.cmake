# One place for the warning and sanitizer flags of our own targets, and the shape of our
# libraries. Generated C code from idlc is compiled without -Werror: its warnings are the
# vendor's, not ours.
function(mitori_target_defaults target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
                              -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Werror>)
  if(MITORI_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# mitori_library(<target> ALIAS <alias> SOURCES <src>... [PUBLIC <lib>...] [PRIVATE <lib>...])
# A static library of ours with its include/ folder public (in the build tree and installed).
function(mitori_library target)
  cmake_parse_arguments(ARG "" "ALIAS" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(${ARG_ALIAS} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  mitori_target_defaults(${target})
endfunction()

# A driver of the arm or the hand as its own target, outside the cores:
#   mitori_driver(<target> FOR arm|hand SOURCES ... [PRIVATE <libs>])
# An OBJECT library, so the object holding its registration (a static ArmDriverRegistry::add
# or HandDriverRegistry::add) is linked into the service although nothing calls it by name.
function(mitori_driver target)
  cmake_parse_arguments(ARG "" "FOR" "SOURCES;PRIVATE" ${ARGN})
  if(NOT ARG_FOR MATCHES "^(arm|hand)$")
    message(FATAL_ERROR "mitori_driver(${target}): FOR arm or FOR hand")
  endif()
  add_library(${target} OBJECT ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE mitori::${ARG_FOR}_core ${ARG_PRIVATE})
  mitori_target_defaults(${target})
  target_link_libraries(mitori-${ARG_FOR} PRIVATE ${target})
endfunction()
