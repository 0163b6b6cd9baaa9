# SPDX-License-Identifier: Apache-2.0
# edgepose_find_opencv(): find OpenCV through its package config, or, where that is missing or
# belongs to another architecture (Debian arm64 multiarch beside amd64 libopencv-dev), find the
# headers and the versioned libopencv_<m>.so.<soversion> files directly.
#
#   edgepose_find_opencv([REQUIRED] <component>... [OPTIONAL_COMPONENTS <component>...])
#
# Defines, in the caller's scope:
#   OpenCV_FOUND           TRUE when every (non-optional) component was found
#   OpenCV_<m>_FOUND       per component, optional ones included
#   OpenCV_LIBS            imported targets of the components found: opencv_<m>
#   OpenCV_INCLUDE_DIRS    header directories
#   OpenCV_VERSION         e.g. 4.6.0
#   EDGEPOSE_OPENCV_FROM   "config" or "fallback"
# Targets: opencv_<m> (as OpenCV's own config names them), IMPORTED GLOBAL in fallback mode.
#
# -DEDGEPOSE_OPENCV_FORCE_FALLBACK=ON skips the package config (useful to test this path).

include_guard(GLOBAL)

option(EDGEPOSE_OPENCV_FORCE_FALLBACK "Do not use OpenCVConfig.cmake; find files directly" OFF)

# Module dependencies (OpenCV 4.x), so that linking opencv_calib3d also links what it uses.
set(_EP_CV_DEPS_core "")
set(_EP_CV_DEPS_flann core)
set(_EP_CV_DEPS_imgproc core)
set(_EP_CV_DEPS_imgcodecs imgproc core)
set(_EP_CV_DEPS_videoio imgcodecs imgproc core)
set(_EP_CV_DEPS_features2d flann imgproc core)
set(_EP_CV_DEPS_calib3d features2d flann imgproc core)
set(_EP_CV_DEPS_dnn imgproc core)
set(_EP_CV_DEPS_video calib3d imgproc core)
set(_EP_CV_DEPS_objdetect calib3d imgproc core)

# True when PATH lies in a directory of the target, not of the build machine.
function(_edgepose_cv_path_is_target path out)
  set(ok TRUE)
  if(CMAKE_CROSSCOMPILING)
    set(ok FALSE)
    if(CMAKE_SYSROOT AND path MATCHES "^${CMAKE_SYSROOT}/")
      set(ok TRUE)
    elseif(CMAKE_LIBRARY_ARCHITECTURE AND path MATCHES "/${CMAKE_LIBRARY_ARCHITECTURE}(/|$)")
      set(ok TRUE)
    endif()
  endif()
  set(${out} ${ok} PARENT_SCOPE)
endfunction()

function(edgepose_find_opencv)
  cmake_parse_arguments(PARSE_ARGV 0 _ep "REQUIRED" "" "OPTIONAL_COMPONENTS")
  set(req ${_ep_UNPARSED_ARGUMENTS})
  set(opt ${_ep_OPTIONAL_COMPONENTS})
  if(NOT req AND NOT opt)
    set(req core)
  endif()
  set(all ${req} ${opt})

  # ---- 1. the package config, unless it is for another architecture -----------------------
  set(use_config TRUE)
  if(EDGEPOSE_OPENCV_FORCE_FALLBACK)
    set(use_config FALSE)
  elseif(CMAKE_CROSSCOMPILING AND OpenCV_DIR)
    _edgepose_cv_path_is_target("${OpenCV_DIR}" ok)
    if(NOT ok)
      message(STATUS "edgepose: ignoring OpenCV_DIR=${OpenCV_DIR} (not a "
                     "${CMAKE_LIBRARY_ARCHITECTURE} directory)")
      set(use_config FALSE)
    endif()
  endif()
  if(use_config)
    find_package(OpenCV QUIET COMPONENTS ${req} OPTIONAL_COMPONENTS ${opt})
    if(OpenCV_FOUND AND CMAKE_CROSSCOMPILING)
      _edgepose_cv_path_is_target("${OpenCV_DIR}" ok)
      if(NOT ok)
        message(FATAL_ERROR
          "edgepose: find_package(OpenCV) found a host config (${OpenCV_DIR}) while "
          "cross-compiling for ${CMAKE_LIBRARY_ARCHITECTURE}. Its targets would link host "
          "libraries; check CMAKE_FIND_ROOT_PATH_MODE_PACKAGE/CMAKE_IGNORE_PATH in the "
          "toolchain file or pass -DEDGEPOSE_OPENCV_FORCE_FALLBACK=ON.")
      endif()
    endif()
    if(OpenCV_FOUND)
      set(libs "")
      foreach(m IN LISTS all)
        if(TARGET opencv_${m})
          set(OpenCV_${m}_FOUND TRUE PARENT_SCOPE)
          list(APPEND libs opencv_${m})
        else()
          set(OpenCV_${m}_FOUND FALSE PARENT_SCOPE)
        endif()
      endforeach()
      set(OpenCV_FOUND TRUE PARENT_SCOPE)
      set(OpenCV_LIBS ${libs} PARENT_SCOPE)
      set(OpenCV_INCLUDE_DIRS "${OpenCV_INCLUDE_DIRS}" PARENT_SCOPE)
      set(OpenCV_VERSION "${OpenCV_VERSION}" PARENT_SCOPE)
      set(EDGEPOSE_OPENCV_FROM config PARENT_SCOPE)
      message(STATUS "edgepose: OpenCV ${OpenCV_VERSION} from ${OpenCV_DIR} (${libs})")
      return()
    endif()
  endif()

  # ---- 2. fallback: headers and versioned shared libraries --------------------------------
  find_path(EDGEPOSE_OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4
            DOC "OpenCV 4 headers (…/include/opencv4)")
  # Debian puts the architecture-specific cvconfig.h under /usr/include/<triple>/opencv4.
  find_path(EDGEPOSE_OpenCV_ARCH_INCLUDE_DIR opencv2/cvconfig.h PATH_SUFFIXES opencv4
            DOC "OpenCV 4 architecture-specific headers")
  mark_as_advanced(EDGEPOSE_OpenCV_INCLUDE_DIR EDGEPOSE_OpenCV_ARCH_INCLUDE_DIR)

  set(ver "")
  if(EDGEPOSE_OpenCV_INCLUDE_DIR AND EXISTS "${EDGEPOSE_OpenCV_INCLUDE_DIR}/opencv2/core/version.hpp")
    file(STRINGS "${EDGEPOSE_OpenCV_INCLUDE_DIR}/opencv2/core/version.hpp" vlines
         REGEX "^#define CV_VERSION_(MAJOR|MINOR|REVISION)[ \t]+[0-9]+")
    foreach(part MAJOR MINOR REVISION)
      string(REGEX REPLACE ".*#define CV_VERSION_${part}[ \t]+([0-9]+).*" "\\1" v_${part} "${vlines}")
    endforeach()
    set(ver "${v_MAJOR}.${v_MINOR}.${v_REVISION}")
  endif()

  set(incs "${EDGEPOSE_OpenCV_INCLUDE_DIR}")
  if(EDGEPOSE_OpenCV_ARCH_INCLUDE_DIR AND NOT EDGEPOSE_OpenCV_ARCH_INCLUDE_DIR STREQUAL EDGEPOSE_OpenCV_INCLUDE_DIR)
    list(APPEND incs "${EDGEPOSE_OpenCV_ARCH_INCLUDE_DIR}")
  endif()

  # Library names: the unversioned dev symlink, then the Debian soversion (4.6 -> 406), then
  # upstream's (4.6).
  set(sovers "")
  if(ver)
    if(v_MINOR LESS 10)
      list(APPEND sovers "${v_MAJOR}0${v_MINOR}")
    else()
      list(APPEND sovers "${v_MAJOR}${v_MINOR}")
    endif()
    list(APPEND sovers "${v_MAJOR}.${v_MINOR}" "${ver}")
  endif()

  # Dependencies first, so INTERFACE_LINK_LIBRARIES can refer to existing targets.
  set(wanted "")
  foreach(m IN LISTS all)
    foreach(d IN LISTS _EP_CV_DEPS_${m})
      list(APPEND wanted ${d})
    endforeach()
  endforeach()
  list(APPEND wanted ${all})
  list(REMOVE_DUPLICATES wanted)
  set(order core flann imgproc imgcodecs features2d calib3d videoio video dnn objdetect)
  set(sorted "")
  foreach(m IN LISTS order)
    if(m IN_LIST wanted)
      list(APPEND sorted ${m})
    endif()
  endforeach()
  foreach(m IN LISTS wanted)
    if(NOT m IN_LIST sorted)
      list(APPEND sorted ${m})
    endif()
  endforeach()

  set(found_mods "")
  foreach(m IN LISTS sorted)
    set(names opencv_${m})
    foreach(s IN LISTS sovers)
      list(APPEND names libopencv_${m}.so.${s})
    endforeach()
    find_library(EDGEPOSE_OpenCV_${m}_LIBRARY NAMES ${names} NAMES_PER_DIR
                 DOC "OpenCV ${m} shared library")
    mark_as_advanced(EDGEPOSE_OpenCV_${m}_LIBRARY)
    set(lib "${EDGEPOSE_OpenCV_${m}_LIBRARY}")
    set(deps_ok TRUE)
    foreach(d IN LISTS _EP_CV_DEPS_${m})
      if(NOT d IN_LIST found_mods)
        set(deps_ok FALSE)
      endif()
    endforeach()
    if(lib AND EDGEPOSE_OpenCV_INCLUDE_DIR AND deps_ok)
      _edgepose_cv_path_is_target("${lib}" ok)
      if(NOT ok)
        message(FATAL_ERROR "edgepose: OpenCV ${m} resolved to a host library (${lib})")
      endif()
      if(NOT TARGET opencv_${m})
        add_library(opencv_${m} SHARED IMPORTED GLOBAL)
        set(link_deps "")
        foreach(d IN LISTS _EP_CV_DEPS_${m})
          list(APPEND link_deps opencv_${d})
        endforeach()
        set_target_properties(opencv_${m} PROPERTIES
          IMPORTED_LOCATION "${lib}"
          INTERFACE_INCLUDE_DIRECTORIES "${incs}"
          INTERFACE_LINK_LIBRARIES "${link_deps}")
      endif()
      list(APPEND found_mods ${m})
    endif()
  endforeach()

  set(all_req TRUE)
  set(libs "")
  foreach(m IN LISTS all)
    if(m IN_LIST found_mods)
      set(OpenCV_${m}_FOUND TRUE PARENT_SCOPE)
      list(APPEND libs opencv_${m})
    else()
      set(OpenCV_${m}_FOUND FALSE PARENT_SCOPE)
      if(m IN_LIST req)
        set(all_req FALSE)
        list(APPEND missing ${m})
      endif()
    endif()
  endforeach()

  set(OpenCV_FOUND ${all_req} PARENT_SCOPE)
  set(OpenCV_LIBS ${libs} PARENT_SCOPE)
  set(OpenCV_INCLUDE_DIRS "${incs}" PARENT_SCOPE)
  set(OpenCV_VERSION "${ver}" PARENT_SCOPE)
  set(EDGEPOSE_OPENCV_FROM fallback PARENT_SCOPE)
  if(all_req)
    message(STATUS "edgepose: OpenCV ${ver} (fallback, ${CMAKE_LIBRARY_ARCHITECTURE}): ${libs}")
  else()
    string(CONCAT msg "edgepose: OpenCV components not found for ${CMAKE_LIBRARY_ARCHITECTURE}: ${missing}"
            " (headers: ${EDGEPOSE_OpenCV_INCLUDE_DIR}). On Debian multiarch install"
            " libopencv-<m>-dev:<arch> or libopencv-<m>406:<arch> (imgcodecs: only in an arm64 sysroot, tools/cross/make_sysroot_aarch64.sh); see tools/cross/setup_aarch64.sh")
    if(_ep_REQUIRED)
      message(FATAL_ERROR "${msg}")
    else()
      message(STATUS "${msg}")
    endif()
  endif()
endfunction()
