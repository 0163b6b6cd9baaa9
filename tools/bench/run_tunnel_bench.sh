#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Tunnel-sequence odometry benchmark against PCL 1.13 on simulated VLP-16 sweeps (label bench,
# not in CI). Installs libpcl-dev if missing, builds build/bench, runs it on one thread.
# Usage: run_tunnel_bench.sh [SWEEPS [PRESETS]] (default 120 "features,mixed:260", about 4 min);
# "30 features" is a quick run (under a minute).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
if ! dpkg-query -W -f='${Status}' libpcl-dev 2>/dev/null | grep -q "install ok installed"; then
  sudo=""; [[ $(id -u) -ne 0 ]] && sudo=sudo
  DEBIAN_FRONTEND=noninteractive $sudo apt-get -o DPkg::Lock::Timeout=1200 install -y -qq --no-install-recommends libpcl-dev
fi
cmake --preset host-sim -B build/bench -DEDGEPOSE_BUILD_BENCHMARKS=ON -DEDGEPOSE_WARNINGS_AS_ERRORS=OFF
cmake --build build/bench --target bench_tunnel_odometry -j2
echo "commit $(git rev-parse --short HEAD), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
OMP_NUM_THREADS=1 build/bench/tests/bench/bench_tunnel_odometry "${1:-120}" "${2:-features,mixed:260}"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
