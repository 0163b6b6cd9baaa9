# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(edgepose VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Fixed-memory pose estimators and a HAL for edge boards")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(edgepose_target_defaults)
include(edgepose_backend_option)
include(edgepose_backends)

option(EDGEPOSE_BUILD_TESTS "Build the test suites" ON)

# Required, header-only or small: the vocabulary and board files need them everywhere.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tl-expected REQUIRED)
find_package(yaml-cpp REQUIRED)

edgepose_backend_option(OPENCV    "Image decoding and vision backends (OpenCV)")
edgepose_backend_option(ARAVIS    "GigE Vision cameras (Aravis 0.8)")
edgepose_backend_option(LIBCAMERA "CSI cameras (libcamera)")
edgepose_backend_option(LIBMODBUS "Modbus TCP/RTU outputs (libmodbus)")
edgepose_backend_option(SOCKETCAN "CAN outputs (Linux SocketCAN)")
edgepose_backend_option(OPENNI2   "RGB-D sensors (OpenNI2)")

add_subdirectory(hal)
add_subdirectory(estimators)
add_subdirectory(tools)

if(EDGEPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

edgepose_print_summary()
