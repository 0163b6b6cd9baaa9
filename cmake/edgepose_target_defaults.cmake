# SPDX-License-Identifier: Apache-2.0
# One helper that every edgepose target calls: standard, warnings, alias.

option(EDGEPOSE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

# edgepose_target_defaults(<target>)
# C++20, no extensions, the project's warning set, -Werror when asked.
function(edgepose_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(EDGEPOSE_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# edgepose_library(<name> SOURCES ... DEPS ...)
# Declares edgepose_<name> with alias edgepose::<name> and an include/ folder.
function(edgepose_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(edgepose_${name} ${ARG_SOURCES})
  add_library(edgepose::${name} ALIAS edgepose_${name})
  target_include_directories(edgepose_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(edgepose_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  edgepose_target_defaults(edgepose_${name})
endfunction()
