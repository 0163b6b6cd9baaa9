#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Build a separate Debian 12 arm64 sysroot (mmdebstrap, extract variant: no emulation, no
# maintainer scripts). Needed only for what multiarch cannot install beside the host's amd64
# packages, chiefly libopencv-imgcodecs (its libgdal32 chain is not Multi-Arch: same).
#
#   tools/cross/make_sysroot_aarch64.sh [DIR]      (default build/sysroot-aarch64, ~870 MB, ~3 min)
#   EDGEPOSE_SYSROOT=DIR tools/cross/build_and_test_aarch64.sh
# Idempotent: does nothing when DIR/.edgepose-sysroot matches the package list.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
DIR=${1:-$ROOT/build/sysroot-aarch64}
MIRROR=${EDGEPOSE_DEBIAN_MIRROR:-http://deb.debian.org/debian}
PKGS=libc6-dev,libstdc++-12-dev,libgcc-12-dev,libopencv-core-dev,libopencv-imgproc-dev,libopencv-imgcodecs-dev,libopencv-calib3d-dev,libyaml-cpp-dev,libgtest-dev,libgmock-dev,libeigen3-dev,libexpected-dev,libmodbus-dev,libaravis-dev,libusb-1.0-0-dev${EDGEPOSE_SYSROOT_EXTRA:+,$EDGEPOSE_SYSROOT_EXTRA}

if [[ -f "$DIR/.edgepose-sysroot" && "$(cat "$DIR/.edgepose-sysroot")" == "$PKGS" ]]; then
  echo "[make_sysroot] $DIR up to date"; exit 0
fi
command -v mmdebstrap >/dev/null ||
  apt-get install -y -q --no-install-recommends --no-remove -o DPkg::Lock::Timeout=1200 mmdebstrap
rm -rf "$DIR"
mkdir -p "$(dirname "$DIR")"
mmdebstrap --variant=extract --arch=arm64 --include="$PKGS" \
  --aptopt='Acquire::Languages "none"' \
  --dpkgopt='path-exclude=/usr/share/{doc,man,locale}/*' \
  bookworm "$DIR" \
  "deb $MIRROR bookworm main" "deb $MIRROR bookworm-updates main" \
  "deb ${MIRROR%/debian}/debian-security bookworm-security main"
# Maintainer scripts (update-alternatives) do not run in the extract variant, and mmdebstrap
# skips customize hooks there: recreate the BLAS/LAPACK links libopencv_core.so needs.
( cd "$DIR/usr/lib/aarch64-linux-gnu" &&
  ln -sfn blas/libblas.so.3 libblas.so.3 && ln -sfn lapack/liblapack.so.3 liblapack.so.3 )
echo "$PKGS" > "$DIR/.edgepose-sysroot"
echo "[make_sysroot] ready: EDGEPOSE_SYSROOT=$DIR"
