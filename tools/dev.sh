#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's two commands:
#   bash tools/dev.sh demo   set up this Debian 12 machine, build host-sim, run the host-sim board
#   bash tools/dev.sh test   set up, build, run the whole test suite (host, then aarch64 under qemu)
# Both are idempotent: packages already installed are not fetched again.
# EDGEPOSE_SKIP_CROSS=1 leaves out the aarch64 half of `test`.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)

log() { printf '\n== %s\n' "$*"; }

# install_packages FILE: apt-get install whatever of FILE's packages is missing.
install_packages() {
  local missing=()
  while read -r pkg; do
    [[ -z "$pkg" || "$pkg" == \#* ]] && continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done < "$1"
  if ((${#missing[@]})); then
    log "installing ${missing[*]}"
    local sudo=""
    [[ $(id -u) -ne 0 ]] && sudo=sudo
    $sudo apt-get -o DPkg::Lock::Timeout=1200 update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get -o DPkg::Lock::Timeout=1200 install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

build_host() {
  install_packages tools/setup/host_packages.txt
  log "configure + build (preset host-sim)"
  cmake --preset host-sim
  cmake --build --preset host-sim
}

case "${1:-}" in
  demo)
    build_host
    if [[ ! -f out/host-sim-tunnel/poses.txt ]]; then
      log "edgepose tunnel-sim: 100 sweeps of a featured mine roadway -> out/host-sim-tunnel"
      build/host-sim/tools/edgepose/edgepose tunnel-sim --preset features --sweeps 100 --out out/host-sim-tunnel
    fi
    log "edgepose run --board boards/host-sim/board.yaml (poses -> out/host-sim-poses.csv)"
    build/host-sim/tools/edgepose/edgepose run --board boards/host-sim/board.yaml
    ;;
  test)
    start=$(date +%s)
    build_host
    log "host tests (ctest, every label)"
    ctest --preset host-sim
    if [[ "${EDGEPOSE_SKIP_CROSS:-0}" != 1 ]]; then
      log "aarch64 cross-build and its tests under qemu-aarch64-static"
      bash tools/cross/build_and_test_aarch64.sh
    fi
    log "all tests passed in $(( $(date +%s) - start )) s"
    ;;
  *)
    echo "usage: bash tools/dev.sh demo|test" >&2
    exit 2
    ;;
esac
