# SPDX-License-Identifier: Apache-2.0
# One contract suite per interface, run against every backend this build has (ctest -L contract).
set(contract_deps edgepose::hal_mock edgepose::hal_replay edgepose_test_support)
foreach(iface scan_source frame_source rgbd_source pose_sink can_bus modbus_link clock)
  edgepose_test(contract_${iface} LABEL contract SOURCES ${iface}_contract_test.cpp DEPS ${contract_deps})
  target_include_directories(contract_${iface} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(EDGEPOSE_HAVE_OPENCV AND EDGEPOSE_HAVE_OPENCV_IMGCODECS)
    target_compile_definitions(contract_${iface} PRIVATE EDGEPOSE_HAVE_IMAGE_CODECS=1)
  endif()
endforeach()
