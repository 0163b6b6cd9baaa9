# SPDX-License-Identifier: Apache-2.0
# File-backed backends: point-cloud and image folders, RGB-D pairs, pose and CAN logs. Always built;
# with OpenCV's imgcodecs, image folders also decode PNG/JPEG.
set(image_codec src/image_file_pnm_only.cpp)
if(EDGEPOSE_HAVE_OPENCV AND EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  set(image_codec src/image_file_opencv.cpp)
  edgepose_backend_note(OPENCV "PNG/JPEG replay (hal_replay)")
endif()

edgepose_library(hal_replay
  SOURCES src/file_bytes.cpp src/point_cloud_file.cpp src/pcd_format.cpp src/ply_format.cpp
          src/kitti_format.cpp src/lzf.cpp src/text_scanner.cpp src/pnm_image.cpp ${image_codec}
          src/file_sequence.cpp src/replay_sample.cpp src/file_scan_source.cpp src/image_folder_frame_source.cpp
          src/rgbd_folder_source.cpp src/pose_file_sink.cpp src/candump_can_bus.cpp
  PUBLIC_DEPS edgepose::hal)
if(EDGEPOSE_HAVE_OPENCV AND EDGEPOSE_HAVE_OPENCV_IMGCODECS)
  target_link_libraries(edgepose_hal_replay PRIVATE edgepose_dep::opencv)
endif()
