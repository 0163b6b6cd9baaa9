# SPDX-License-Identifier: Apache-2.0
add_subdirectory(edgepose)
add_subdirectory(tunnel_sim)
