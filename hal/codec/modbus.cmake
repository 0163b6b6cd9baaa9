# SPDX-License-Identifier: Apache-2.0
# Modbus: 32-bit word orders and the register map (docs/register-map.md).
target_sources(edgepose_hal_codec PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/modbus_words.cpp
                                          ${CMAKE_CURRENT_SOURCE_DIR}/src/modbus_register_map.cpp)
