# SPDX-License-Identifier: Apache-2.0
# GigE Vision cameras through Aravis 0.8 (AravisFrameSource), built when EDGEPOSE_WITH_ARAVIS
# resolves on. The GVSP block-id tracker and the GVCP register reader need no Aravis, but only
# this backend uses them, so they live and build here.
if(EDGEPOSE_HAVE_ARAVIS)
  edgepose_library(hal_aravis
    SOURCES src/block_id_tracker.cpp src/gvcp_client.cpp src/aravis_error.cpp src/camera_features.cpp
            src/aravis_frame_source.cpp
    PUBLIC_DEPS edgepose::hal
    PRIVATE_DEPS edgepose_dep::aravis-0.8)
  find_package(Threads REQUIRED)
  target_link_libraries(edgepose_hal_aravis PRIVATE Threads::Threads)
  # For users (the CLI's backend registry) that mark the backend built.
  target_compile_definitions(edgepose_hal_aravis PUBLIC EDGEPOSE_HAVE_ARAVIS=1)
  edgepose_backend_note(ARAVIS "AravisFrameSource (hal_aravis)")
endif()
