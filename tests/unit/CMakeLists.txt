# SPDX-License-Identifier: Apache-2.0
edgepose_test(unit_core LABEL unit SOURCES core_types_test.cpp rotation_test.cpp DEPS edgepose::core)
edgepose_test(unit_replay_formats LABEL unit
              SOURCES point_cloud_file_test.cpp point_cloud_mutation_test.cpp pnm_image_test.cpp file_bytes_test.cpp
              DEPS edgepose::hal_replay edgepose_test_support)
edgepose_test(unit_board_file LABEL unit SOURCES board_file_test.cpp trajectory_metrics_test.cpp DEPS edgepose::runtime edgepose_test_support)
edgepose_test(unit_registration LABEL unit SOURCES registration_test.cpp DEPS edgepose::est_registration edgepose_test_support)
edgepose_test(unit_lidar_odometry LABEL unit SOURCES deskew_test.cpp lidar_odometry_test.cpp lidar_odometry_roadway_test.cpp
              DEPS edgepose::est_lidar_odometry edgepose::tunnel_sim)
edgepose_test(unit_cell_runtime LABEL unit SOURCES modbus_cell_sink_test.cpp stall_watchdog_test.cpp DEPS edgepose::runtime edgepose::hal_mock)
