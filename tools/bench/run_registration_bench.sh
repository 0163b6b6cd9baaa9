#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Registration benchmark against PCL 1.13 on the real outdoor pair (label bench, not in CI).
# Installs libpcl-dev if missing (about 3 minutes, 273 packages), builds build/bench, runs it.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
if ! dpkg-query -W -f='${Status}' libpcl-dev 2>/dev/null | grep -q "install ok installed"; then
  sudo=""; [[ $(id -u) -ne 0 ]] && sudo=sudo
  DEBIAN_FRONTEND=noninteractive $sudo apt-get -o DPkg::Lock::Timeout=1200 install -y -qq --no-install-recommends libpcl-dev
fi
cmake --preset host-sim -B build/bench -DEDGEPOSE_BUILD_BENCHMARKS=ON -DEDGEPOSE_WARNINGS_AS_ERRORS=OFF
cmake --build build/bench --target bench_registration
ctest --test-dir build/bench -L bench --verbose | sed -n '/outdoor pair/,/normal estimation/p'
