# SPDX-License-Identifier: Apache-2.0
# CMake toolchain file for 64-bit Arm Linux (target triple aarch64-linux-gnu).
#
# Knows a target triple and an optional sysroot, never a board (boards pick this file in
# CMakePresets.json). Compilers are found on PATH by name (Debian: crossbuild-essential-arm64).
#
# Two layouts are supported:
#   * No sysroot (default): Debian multiarch on the build machine. arm64 libraries live in
#     /usr/lib/aarch64-linux-gnu, headers in /usr/include and /usr/include/aarch64-linux-gnu,
#     installed with `apt-get install <pkg>:arm64` (tools/cross/setup_aarch64.sh).
#   * Sysroot: -DEDGEPOSE_SYSROOT=/path (or the environment variable EDGEPOSE_SYSROOT), e.g. a
#     tree made with `mmdebstrap --arch=arm64` or copied from a board's root filesystem.
#
# Binaries run through CMAKE_CROSSCOMPILING_EMULATOR (qemu-aarch64-static when found), so
# ctest and gtest_discover_tests work without binfmt_misc. With multiarch, qemu is run WITHOUT
# -L: the arm64 loader and libraries are already at their native paths (and with
# -L /usr/aarch64-linux-gnu an OpenCV program hung, see design/PLATFORM.md).

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(EDGEPOSE_TARGET_TRIPLE aarch64-linux-gnu)
set(CMAKE_LIBRARY_ARCHITECTURE ${EDGEPOSE_TARGET_TRIPLE})

# --- compilers: by name, resolved on PATH --------------------------------------------------
set(CMAKE_C_COMPILER ${EDGEPOSE_TARGET_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${EDGEPOSE_TARGET_TRIPLE}-g++)
set(CMAKE_ASM_COMPILER ${EDGEPOSE_TARGET_TRIPLE}-gcc)

# --- sysroot --------------------------------------------------------------------------------
# The cache variable wins over the environment variable. try_compile projects get the value
# through CMAKE_TRY_COMPILE_PLATFORM_VARIABLES.
if(NOT DEFINED EDGEPOSE_SYSROOT AND DEFINED ENV{EDGEPOSE_SYSROOT})
  set(EDGEPOSE_SYSROOT "$ENV{EDGEPOSE_SYSROOT}")
endif()
set(EDGEPOSE_SYSROOT "${EDGEPOSE_SYSROOT}" CACHE PATH
    "Root of an aarch64 target filesystem; empty means Debian multiarch on this machine")
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES EDGEPOSE_SYSROOT)

if(EDGEPOSE_SYSROOT)
  if(NOT IS_DIRECTORY "${EDGEPOSE_SYSROOT}")
    message(FATAL_ERROR "EDGEPOSE_SYSROOT='${EDGEPOSE_SYSROOT}' is not a directory")
  endif()
  set(CMAKE_SYSROOT "${EDGEPOSE_SYSROOT}")
  set(CMAKE_FIND_ROOT_PATH "${EDGEPOSE_SYSROOT}")
  set(_ep_pc_root "${EDGEPOSE_SYSROOT}")
  set(ENV{PKG_CONFIG_SYSROOT_DIR} "${EDGEPOSE_SYSROOT}")
  # Library symlinks in a Debian root filesystem may be absolute; rpath-link keeps the
  # linker resolving NEEDED entries inside the sysroot.
  string(APPEND CMAKE_EXE_LINKER_FLAGS_INIT
    " -Wl,-rpath-link,${EDGEPOSE_SYSROOT}/lib/${EDGEPOSE_TARGET_TRIPLE}"
    " -Wl,-rpath-link,${EDGEPOSE_SYSROOT}/usr/lib/${EDGEPOSE_TARGET_TRIPLE}")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS_INIT
    " -Wl,-rpath-link,${EDGEPOSE_SYSROOT}/lib/${EDGEPOSE_TARGET_TRIPLE}"
    " -Wl,-rpath-link,${EDGEPOSE_SYSROOT}/usr/lib/${EDGEPOSE_TARGET_TRIPLE}")
else()
  # Multiarch: the cross compiler already searches /usr/include/aarch64-linux-gnu and
  # /usr/lib/aarch64-linux-gnu; CMake's find_* add lib/<CMAKE_LIBRARY_ARCHITECTURE>.
  set(_ep_pc_root "")
  unset(ENV{PKG_CONFIG_SYSROOT_DIR})
  # Keep the build machine's own multiarch directories out of every find_* search, so an
  # amd64 library or package config can never satisfy an arm64 lookup.
  find_program(_EP_DPKG_ARCHITECTURE dpkg-architecture)
  mark_as_advanced(_EP_DPKG_ARCHITECTURE)
  if(_EP_DPKG_ARCHITECTURE)
    execute_process(COMMAND ${_EP_DPKG_ARCHITECTURE} -qDEB_BUILD_MULTIARCH
                    OUTPUT_VARIABLE _ep_build_multiarch OUTPUT_STRIP_TRAILING_WHITESPACE
                    ERROR_QUIET)
    if(_ep_build_multiarch AND NOT _ep_build_multiarch STREQUAL EDGEPOSE_TARGET_TRIPLE)
      foreach(_ep_d /usr/lib/${_ep_build_multiarch} /lib/${_ep_build_multiarch}
                    /usr/include/${_ep_build_multiarch}
                    /usr/lib/${_ep_build_multiarch}/cmake
                    /usr/local/lib/${_ep_build_multiarch})
        list(APPEND CMAKE_IGNORE_PATH ${_ep_d})
      endforeach()
      list(REMOVE_DUPLICATES CMAKE_IGNORE_PATH)
    endif()
  endif()
endif()

# Programs (compilers, code generators) come from the build machine; libraries, headers and
# package configs only from the target (sysroot or multiarch directories).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# --- pkg-config -----------------------------------------------------------------------------
# PKG_CONFIG_LIBDIR replaces the default search path, so host (amd64) .pc files are not seen.
set(_ep_pc_libdir
    "${_ep_pc_root}/usr/lib/${EDGEPOSE_TARGET_TRIPLE}/pkgconfig:${_ep_pc_root}/usr/share/pkgconfig")
if(EDGEPOSE_SYSROOT)
  string(APPEND _ep_pc_libdir ":${_ep_pc_root}/usr/lib/pkgconfig")
endif()
set(ENV{PKG_CONFIG_LIBDIR} "${_ep_pc_libdir}")
set(ENV{PKG_CONFIG_PATH} "")
find_program(PKG_CONFIG_EXECUTABLE NAMES ${EDGEPOSE_TARGET_TRIPLE}-pkg-config pkg-config)

# --- emulator -------------------------------------------------------------------------------
find_program(EDGEPOSE_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64
             DOC "User-mode emulator used to run aarch64 binaries at build and test time")
if(EDGEPOSE_QEMU_AARCH64)
  if(EDGEPOSE_SYSROOT)
    # A separate sysroot holds the loader and libraries: qemu must be pointed at it (-L).
    # The emulator is a one-path wrapper script, so that code taking only the first element
    # of CMAKE_CROSSCOMPILING_EMULATOR (e.g. to start a child process) still gets -L.
    set(_ep_qemu_wrapper "${CMAKE_BINARY_DIR}/edgepose-qemu-aarch64")
    file(CONFIGURE OUTPUT "${_ep_qemu_wrapper}" @ONLY
         CONTENT "#!/bin/sh\n# Generated by toolchains/aarch64-linux-gnu.cmake\nexec '@EDGEPOSE_QEMU_AARCH64@' -L '@EDGEPOSE_SYSROOT@' \"$@\"\n")
    file(CHMOD "${_ep_qemu_wrapper}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
         GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    set(CMAKE_CROSSCOMPILING_EMULATOR "${_ep_qemu_wrapper}")
  else()
    set(CMAKE_CROSSCOMPILING_EMULATOR "${EDGEPOSE_QEMU_AARCH64}")
  endif()
endif()
