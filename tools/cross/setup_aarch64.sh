#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Idempotent installer of the aarch64 cross toolchain, qemu-user and the arm64 dev packages
# that coexist with the host's amd64 ones (Debian 12 multiarch). Safe to rerun: nothing is
# done when everything is already there.
#
# Never removes a package: every apt-get call uses --no-remove, and each optional arm64
# package is first simulated and skipped if it would replace an amd64 one.
#
# Usage: sudo tools/cross/setup_aarch64.sh        (root needed only when something is missing)
#   EDGEPOSE_CROSS_OPTIONAL="pkg:arm64 ..."  extra arm64 packages to try
set -euo pipefail

APT_OPTS=(-y -q --no-install-recommends --no-remove -o DPkg::Lock::Timeout=1200)
export DEBIAN_FRONTEND=noninteractive

# Packages that must install; failure is fatal.
REQUIRED=(
  crossbuild-essential-arm64
  qemu-user-static
  libexpected-dev            # arch all, header-only
  libeigen3-dev              # arch all, header-only
  libgtest-dev:arm64         # Multi-Arch: same
  libgmock-dev:arm64
  libopencv-core-dev:arm64   # Multi-Arch: same; libopencv-dev:arm64 is NOT (see PLATFORM.md)
  libopencv-imgproc-dev:arm64
  libyaml-cpp0.7:arm64       # runtime only: libyaml-cpp-dev is not Multi-Arch: same
)
# Packages that are installed only if they coexist with what is there (simulated first).
OPTIONAL=(
  libopencv-imgcodecs406:arm64
  libopencv-calib3d406:arm64
  libopencv-features2d406:arm64
  libopencv-flann406:arm64
  libmodbus-dev:arm64
  libaravis-dev:arm64
  libusb-1.0-0-dev:arm64
  ${EDGEPOSE_CROSS_OPTIONAL:-}
)

log() { printf '[setup_aarch64] %s\n' "$*" >&2; }

is_installed() {  # pkg[:arch]
  [[ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" == installed ]]
}

SUDO=()
if [[ $(id -u) -ne 0 ]]; then SUDO=(sudo); fi

# 1. arm64 as a foreign architecture.
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  log "adding foreign architecture arm64"
  "${SUDO[@]}" dpkg --add-architecture arm64
fi

# 2. Package lists: update only when no arm64 index of the Debian archive is present, or when a
#    required package is unknown to apt. Third-party sources may fail to update offline; that is
#    tolerated, the Debian arm64 index is checked afterwards.
have_arm64_lists() { compgen -G '/var/lib/apt/lists/*debian*_main_binary-arm64_Packages*' >/dev/null; }
missing=()
for p in "${REQUIRED[@]}"; do is_installed "$p" || missing+=("$p"); done
need_update=0
have_arm64_lists || need_update=1
if [[ $need_update -eq 0 && ${#missing[@]} -gt 0 ]]; then
  for p in "${missing[@]}"; do
    apt-cache show "$p" >/dev/null 2>&1 || { need_update=1; break; }
  done
fi
if [[ $need_update -eq 1 ]]; then
  log "apt-get update"
  "${SUDO[@]}" apt-get -q -o DPkg::Lock::Timeout=1200 update || log "apt-get update reported errors (ignored; checking arm64 lists)"
  have_arm64_lists || { log "ERROR: no arm64 package index after apt-get update"; exit 1; }
fi

# 3. Required packages.
if [[ ${#missing[@]} -gt 0 ]]; then
  log "installing: ${missing[*]}"
  "${SUDO[@]}" apt-get install "${APT_OPTS[@]}" "${missing[@]}"
else
  log "required packages already installed"
fi

# 4. Optional packages, one by one, only when the simulation removes nothing.
installed_opt=(); skipped_opt=()
for p in "${OPTIONAL[@]}"; do
  [[ -n "$p" ]] || continue
  if is_installed "$p"; then installed_opt+=("$p"); continue; fi
  if sim=$(apt-get install -s "${APT_OPTS[@]}" "$p" 2>&1) && ! grep -q '^Remv ' <<<"$sim"; then
    if "${SUDO[@]}" apt-get install "${APT_OPTS[@]}" "$p" >/dev/null; then
      installed_opt+=("$p"); continue
    fi
  fi
  skipped_opt+=("$p")
done
log "optional installed: ${installed_opt[*]:-none}"
log "optional skipped (would conflict or unavailable): ${skipped_opt[*]:-none}"

# 5. Sanity: the pieces the toolchain file relies on.
for t in aarch64-linux-gnu-gcc aarch64-linux-gnu-g++ qemu-aarch64-static; do
  command -v "$t" >/dev/null || { log "ERROR: $t not on PATH"; exit 1; }
done
log "ok"
