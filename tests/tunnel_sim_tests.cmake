# SPDX-License-Identifier: Apache-2.0
# The mine-roadway lidar simulator's unit tests (tools/tunnel_sim).
edgepose_test(unit_tunnel_sim LABEL unit SOURCES unit/tunnel_sim_test.cpp
              DEPS edgepose::tunnel_sim edgepose_test_support)
