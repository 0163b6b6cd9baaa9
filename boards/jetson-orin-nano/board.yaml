# Jetson Orin Nano (8 GB) in a robot cell: a Basler GigE camera and a VLP-16 in, Modbus TCP and
# CAN out. Cross-built with toolchains/aarch64-linux-gnu.cmake (preset jetson-orin).
board: jetson-orin-nano
description: Orin Nano carrier with GigE (eth1), lidar port (eth2) and can0; 6 Cortex-A78AE cores
arch: aarch64
toolchain: aarch64-linux-gnu
backends:
  opencv: on
  aravis: on
  libcamera: off
  libmodbus: on
  socketcan: on
  openni2: off
capacities:
  max_points: 65536        # VLP-16: 28.8k points per 10 Hz sweep, with margin for HDL-32E
  max_file_bytes: 8388608
  buffers: 6
  max_image_width: 3840    # Basler acA3800-10gc
  max_image_height: 2748
sources:
  lidar:
    backend: velodyne-udp
    address: 192.168.2.10   # bind address on eth2
    port: 2368
  camera:
    backend: aravis
    serial: "40012345"
    interface: eth1
estimator:
  kind: scan-centroid
  input: lidar
outputs:
  - kind: modbus-tcp          # the cell PLC polls this (docs/register-map.md)
    address: 192.168.1.20     # the cell network's interface only
    port: 502
    unit_id: 1
    max_clients: 2
    register_map: {rotation: intrinsic_zyx, length_unit: mm, angle_unit: deg, number_format: float32, word_order: cdab}
    handshake: {mode: triggered, trigger_timeout_ms: 2000, max_pose_age_ms: 500, peer_heartbeat_timeout_ms: 3000}
  - kind: socketcan           # bus-off recovery: ip link set can0 type can bitrate 500000 restart-ms 100
    interface: can0
    can: {node_id: 5, angles: intrinsic_zyx, heartbeat_period_ms: 1000}
runner:
  status_period_ms: 1000
  acquire_timeout_ms: 200
