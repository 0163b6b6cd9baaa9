#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Registration benchmark against PCL 1.13 on the real outdoor pair (label bench, not in CI).
# Installs libpcl-dev if missing (about 3 minutes, 273 packages), builds build/bench, runs it.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
source tools/bench/pcl_bench_build.sh
pcl_bench_build bench_registration
build/bench/tests/bench/bench_registration
