# SPDX-License-Identifier: Apache-2.0
add_subdirectory(binpick_sim)  # before edgepose: the CLI links it when it was built
add_subdirectory(edgepose)
add_subdirectory(tunnel_sim)
