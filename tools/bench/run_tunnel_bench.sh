#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Tunnel-sequence odometry benchmark against PCL 1.13 on simulated VLP-16 sweeps (label bench,
# not in CI). Installs libpcl-dev if missing, builds build/bench, runs it on one thread.
# Usage: run_tunnel_bench.sh [SWEEPS [PRESETS]] (default 120 "features,mixed:260", about 4 min);
# "30 features" is a quick run (under a minute).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
source tools/bench/pcl_bench_build.sh
pcl_bench_build bench_tunnel_odometry
echo "commit $(git rev-parse --short HEAD), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
OMP_NUM_THREADS=1 build/bench/tests/bench/bench_tunnel_odometry "${1:-120}" "${2:-features,mixed:260}"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
