# Jetson Xavier NX on a quadrotor: an Ouster OS-1 in, MAVLink to the flight controller out.
# Cross-built with toolchains/aarch64-linux-gnu.cmake (preset jetson-orin: same target triple).
board: jetson-xavier-nx
description: Xavier NX carrier on a drone; OS-1-32 on eth0, flight controller on UDP 14550
arch: aarch64
toolchain: aarch64-linux-gnu
backends:
  opencv: on
  aravis: off
  libcamera: off
  libmodbus: off
  socketcan: on
  openni2: off
capacities:
  max_points: 65536        # OS-1-32 at 1024x10: 32768 points per sweep
  max_file_bytes: 8388608
  buffers: 4
sources:
  lidar:
    backend: ouster-udp
    address: 169.254.10.2
    port: 7502
    lidar: os1
    meta: /etc/edgepose/os1-32-metadata.json   # fetched from the sensor at install (its HTTP API)
estimator:
  kind: scan-centroid
  input: lidar
outputs:
  - kind: mavlink-udp
    address: 127.0.0.1
    port: 14550
runner:
  status_period_ms: 1000
  acquire_timeout_ms: 150
