# host-sim-camera: a camera pipeline on any Linux host, no hardware. A folder of views of a
# textured planar target (data/make_views.py renders them at the poses in data/views/poses.csv)
# is replayed as a camera at 10 Hz into the planar-target estimator; the camera-from-target
# poses go to a CSV file and a Modbus TCP cell on 127.0.0.1:1503. For the GigE simulator instead
# (arv-fake-gv-camera-0.8 -i 127.0.0.1, in a private network namespace: docs/aravis.md), replace
# the source with:   cam: {backend: aravis, address: 127.0.0.1, camera: {roi: {width: 640, height: 480}}}
board: host-sim-camera
description: Simulated camera on the build host; replays rendered views of a planar target
arch: x86_64
backends:
  opencv: on
  aravis: auto
  libcamera: off
  libmodbus: auto
  socketcan: off
  openni2: off
capacities:
  buffers: 3
  max_image_width: 640
  max_image_height: 480
sources:
  cam:
    backend: replay-images
    path: data/views
    rate_hz: 10
    loop: true
estimator:
  kind: planar-target
  input: cam
  planar_target:
    template: data/target.png
    target_size_m: [0.4, 0.3]
    intrinsics: data/K.yaml
    detector: fast-hessian
    tracking: true
outputs:
  - kind: pose-file
    path: out/host-sim-camera-poses.csv
    format: csv
  # Try: mbpoll -m tcp -p 1503 -a 1 -t 4:float -B -r 39 -c 7 -1 127.0.0.1
  - kind: modbus-tcp
    address: 127.0.0.1
    port: 1503
    unit_id: 1
    register_map: {rotation: quaternion_wxyz, length_unit: mm, number_format: float32, word_order: abcd}
runner:
  status_period_ms: 1000
  acquire_timeout_ms: 500
  max_frames: 36
