# SPDX-License-Identifier: Apache-2.0
add_subdirectory(core)

# The interfaces: headers in include/, their lifecycle glue in src/.
add_library(edgepose_hal src/component.cpp src/interfaces.cpp src/steady_clock.cpp)
add_library(edgepose::hal ALIAS edgepose_hal)
target_include_directories(edgepose_hal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(edgepose_hal PUBLIC edgepose::core)
edgepose_target_defaults(edgepose_hal)

add_subdirectory(mock)
add_subdirectory(replay)
add_subdirectory(lidar)
add_subdirectory(aravis)  # GigE Vision cameras; builds nothing without Aravis
add_subdirectory(codec)
# Bus transports, each in its own folder when present.
foreach(transport modbus socketcan mavlink)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${transport}/CMakeLists.txt)
    add_subdirectory(${transport})
  endif()
endforeach()
