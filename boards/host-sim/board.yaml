# host-sim: the default board. Runs on any Linux host with replay sources and file outputs,
# no hardware. Input paths are relative to this file; output paths to the working directory.
board: host-sim
description: Simulated board on the build host; a drone's lidar odometry over a simulated mine roadway
arch: x86_64
backends:
  opencv: auto
  aravis: off
  libcamera: off
  libmodbus: auto
  socketcan: off
  openni2: off
capacities:
  max_points: 131072
  max_file_bytes: 16777216
  buffers: 4
sources:
  # A VLP-16 flying a featured roadway at 10 Hz, written by `bash tools/dev.sh demo`
  # (edgepose tunnel-sim --preset features --sweeps 100 --out out/host-sim-tunnel).
  lidar:
    backend: replay-kitti
    path: ../../out/host-sim-tunnel/velodyne
    rate_hz: 10
    loop: false
estimator:
  kind: lidar-odometry
  input: lidar
outputs:
  - kind: pose-file
    path: out/host-sim-poses.csv
    format: csv
  # A robot cell's view of the same poses (docs/register-map.md), on loopback only. Try:
  #   mbpoll -m tcp -p 1502 -a 1 -t 4:float -B -r 39 -c 7 -1 127.0.0.1
  - kind: modbus-tcp
    address: 127.0.0.1
    port: 1502
    unit_id: 1
    register_map: {rotation: quaternion_wxyz, length_unit: mm, number_format: float32, word_order: abcd}
    handshake: {mode: continuous, max_pose_age_ms: 500}
runner:
  status_period_ms: 1000
  acquire_timeout_ms: 500
