# SPDX-License-Identifier: Apache-2.0
# Find module for `find_package(yaml-cpp)`: uses yaml-cpp's own package config when it is for
# the target architecture, else finds the header and shared library directly (Debian arm64
# multiarch beside amd64 libyaml-cpp-dev ships no arm64 config). See yaml_cpp_fallback.cmake.
# Provides the targets `yaml-cpp` and `yaml-cpp::yaml-cpp`.
include(${CMAKE_CURRENT_LIST_DIR}/yaml_cpp_fallback.cmake)
if(yaml-cpp_FIND_REQUIRED)
  edgepose_find_yaml_cpp(REQUIRED)
else()
  edgepose_find_yaml_cpp()
endif()
