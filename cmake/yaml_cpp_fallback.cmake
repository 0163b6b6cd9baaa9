# SPDX-License-Identifier: Apache-2.0
# edgepose_find_yaml_cpp(): find yaml-cpp through its package config, or, where that is missing
# or belongs to another architecture, find the header and the shared library directly.
#
# Why: Debian 12's libyaml-cpp-dev is not Multi-Arch: same, so libyaml-cpp-dev:arm64 cannot be
# installed beside the amd64 one. The arm64 runtime (libyaml-cpp0.7:arm64) can; its headers are
# architecture-independent and come from the amd64 -dev package (same source version), and the
# library is only there as libyaml-cpp.so.0.7 (no dev symlink, no arm64 package config).
#
#   edgepose_find_yaml_cpp([REQUIRED])
#
# Defines yaml_cpp_FOUND (and yaml-cpp_FOUND), YAML_CPP_LIBRARIES (= yaml-cpp),
# YAML_CPP_INCLUDE_DIR, and the targets `yaml-cpp` (Debian's config name) and
# `yaml-cpp::yaml-cpp` (upstream 0.8 name) in either mode.

include_guard(GLOBAL)

function(edgepose_find_yaml_cpp)
  cmake_parse_arguments(PARSE_ARGV 0 _ep "REQUIRED" "" "")
  set(use_config TRUE)
  if(EDGEPOSE_YAML_CPP_FORCE_FALLBACK)
    set(use_config FALSE)
  elseif(CMAKE_CROSSCOMPILING AND yaml-cpp_DIR AND
         NOT (yaml-cpp_DIR MATCHES "/${CMAKE_LIBRARY_ARCHITECTURE}/" OR
              (CMAKE_SYSROOT AND yaml-cpp_DIR MATCHES "^${CMAKE_SYSROOT}/")))
    message(STATUS "edgepose: ignoring yaml-cpp_DIR=${yaml-cpp_DIR} (not a "
                   "${CMAKE_LIBRARY_ARCHITECTURE} directory)")
    set(use_config FALSE)
  endif()
  set(yaml-cpp_FOUND FALSE)
  if(use_config)
    find_package(yaml-cpp CONFIG QUIET)
  endif()
  if(yaml-cpp_FOUND AND CMAKE_CROSSCOMPILING)
    if(NOT (yaml-cpp_DIR MATCHES "/${CMAKE_LIBRARY_ARCHITECTURE}/" OR
            (CMAKE_SYSROOT AND yaml-cpp_DIR MATCHES "^${CMAKE_SYSROOT}/")))
      message(FATAL_ERROR "edgepose: find_package(yaml-cpp) found a host config (${yaml-cpp_DIR}) "
                          "while cross-compiling; pass -DEDGEPOSE_YAML_CPP_FORCE_FALLBACK=ON")
    endif()
  endif()

  if(yaml-cpp_FOUND AND (TARGET yaml-cpp OR TARGET yaml-cpp::yaml-cpp))
    if(TARGET yaml-cpp AND NOT TARGET yaml-cpp::yaml-cpp)
      add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
    elseif(TARGET yaml-cpp::yaml-cpp AND NOT TARGET yaml-cpp)
      add_library(yaml-cpp ALIAS yaml-cpp::yaml-cpp)
    endif()
    set(how "config ${yaml-cpp_DIR}")
    set(inc "${YAML_CPP_INCLUDE_DIR}")
  else()
    find_path(EDGEPOSE_YAML_CPP_INCLUDE_DIR yaml-cpp/yaml.h DOC "yaml-cpp headers")
    find_library(EDGEPOSE_YAML_CPP_LIBRARY
                 NAMES yaml-cpp libyaml-cpp.so.0.8 libyaml-cpp.so.0.7 libyaml-cpp.so.0.6
                 NAMES_PER_DIR DOC "yaml-cpp shared library")
    mark_as_advanced(EDGEPOSE_YAML_CPP_INCLUDE_DIR EDGEPOSE_YAML_CPP_LIBRARY)
    if(NOT EDGEPOSE_YAML_CPP_INCLUDE_DIR OR NOT EDGEPOSE_YAML_CPP_LIBRARY)
      string(CONCAT msg "edgepose: yaml-cpp not found (header: ${EDGEPOSE_YAML_CPP_INCLUDE_DIR}, "
              "library: ${EDGEPOSE_YAML_CPP_LIBRARY}). Install libyaml-cpp-dev (headers) and, "
              "when cross-compiling, libyaml-cpp0.7:<arch>.")
      if(_ep_REQUIRED)
        message(FATAL_ERROR "${msg}")
      endif()
      message(STATUS "${msg}")
      set(yaml_cpp_FOUND FALSE PARENT_SCOPE)
      set(yaml-cpp_FOUND FALSE PARENT_SCOPE)
      return()
    endif()
    if(CMAKE_CROSSCOMPILING AND NOT (EDGEPOSE_YAML_CPP_LIBRARY MATCHES "/${CMAKE_LIBRARY_ARCHITECTURE}/"
                                      OR (CMAKE_SYSROOT AND EDGEPOSE_YAML_CPP_LIBRARY MATCHES "^${CMAKE_SYSROOT}/")))
      message(FATAL_ERROR "edgepose: yaml-cpp resolved to a host library (${EDGEPOSE_YAML_CPP_LIBRARY})")
    endif()
    if(NOT TARGET yaml-cpp)
      add_library(yaml-cpp SHARED IMPORTED GLOBAL)
      set_target_properties(yaml-cpp PROPERTIES
        IMPORTED_LOCATION "${EDGEPOSE_YAML_CPP_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${EDGEPOSE_YAML_CPP_INCLUDE_DIR}")
      add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
    endif()
    set(how "fallback ${EDGEPOSE_YAML_CPP_LIBRARY}")
    set(inc "${EDGEPOSE_YAML_CPP_INCLUDE_DIR}")
  endif()
  message(STATUS "edgepose: yaml-cpp from ${how}")
  set(yaml_cpp_FOUND TRUE PARENT_SCOPE)
  set(yaml-cpp_FOUND TRUE PARENT_SCOPE)
  set(YAML_CPP_LIBRARIES yaml-cpp PARENT_SCOPE)
  set(YAML_CPP_INCLUDE_DIR "${inc}" PARENT_SCOPE)
endfunction()
