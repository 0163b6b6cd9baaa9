# host-sim: the default board. Runs on any Linux host with replay sources and file outputs,
# no hardware. Input paths are relative to this file; output paths to the working directory.
board: host-sim
description: Simulated board on the build host; replays shipped scans into the placeholder estimator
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
  lidar:
    backend: replay-pcd
    path: data/scans
    rate_hz: 10
    loop: true
estimator:
  kind: scan-centroid
  input: lidar
  min_points: 50
outputs:
  - kind: pose-file
    path: out/host-sim-poses.csv
    format: csv
runner:
  status_period_ms: 1000
  acquire_timeout_ms: 500
  max_frames: 50
