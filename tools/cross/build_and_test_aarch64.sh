#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Cross-build edgepose for aarch64 and run its tests under qemu-user.
#
#   tools/cross/build_and_test_aarch64.sh [extra cmake configure args...]
#
# Phases (each timed): setup (tools/cross/setup_aarch64.sh), configure, build, test.
# Configures with the `jetson-orin` preset when CMakePresets.json has it (build tree: the
# preset's binaryDir), else with toolchains/aarch64-linux-gnu.cmake directly (build/aarch64).
# Tests: ctest labels unit, contract and alloc (those that exist), run through
# CMAKE_CROSSCOMPILING_EMULATOR.
#
# Environment:
#   EDGEPOSE_SKIP_SETUP=1        do not run the installer
#   EDGEPOSE_CROSS_PRESET=name   configure preset (default jetson-orin; "none" = toolchain only)
#   EDGEPOSE_CROSS_BUILD_DIR=dir build tree (default: preset binaryDir, or build/aarch64)
#   EDGEPOSE_CROSS_LABELS=regex  ctest -L regex (default ^(unit|contract|alloc|integration)$)
#   EDGEPOSE_SYSROOT=dir         use this arm64 sysroot (see the toolchain file)
#   EDGEPOSE_CROSS_SYSROOT=auto|multiarch|sysroot
#       auto (default): Debian multiarch, unless the preset sets EDGEPOSE_WITH_OPENCV=ON and
#       libopencv-imgcodecs cannot be had for arm64 beside amd64 OpenCV (it never can on
#       Debian 12): then build/sysroot-aarch64 is made (tools/cross/make_sysroot_aarch64.sh,
#       ~870 MB, 3-5 min once) and used. multiarch/sysroot force one or the other.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$ROOT"
PRESET=${EDGEPOSE_CROSS_PRESET:-jetson-orin}
SYSROOT_MODE=${EDGEPOSE_CROSS_SYSROOT:-multiarch}
LABELS=${EDGEPOSE_CROSS_LABELS:-'^(unit|contract|alloc|integration)$'}
JOBS=$(nproc 2>/dev/null || echo 2)

declare -a PHASES=() TIMES=()
now() { date +%s.%N; }
report() {
  local rc=$?
  echo "---- aarch64 cross build: phase timings ----"
  for i in "${!PHASES[@]}"; do printf '  %-10s %8.1f s\n' "${PHASES[$i]}" "${TIMES[$i]}"; done
  if [[ $rc -eq 0 ]]; then echo "RESULT: OK"; else echo "RESULT: FAILED (exit $rc) in phase ${CURRENT:-?}"; fi
}
trap report EXIT
phase() {  # name command...
  CURRENT=$1; shift
  echo "==== [$CURRENT] $*"
  local t0; t0=$(now)
  "$@"
  PHASES+=("$CURRENT"); TIMES+=("$(awk -v a="$t0" -v b="$(now)" 'BEGIN{print b-a}')")
}

# ---- setup ------------------------------------------------------------------------------
if [[ "${EDGEPOSE_SKIP_SETUP:-0}" != 1 ]]; then
  phase setup "$ROOT/tools/cross/setup_aarch64.sh"
fi

# ---- configure ----------------------------------------------------------------------------
GEN=()
command -v ninja >/dev/null && GEN=(-G Ninja)
use_preset=0
if [[ "$PRESET" != none && -f CMakePresets.json ]] &&
   cmake --list-presets=configure 2>/dev/null | grep -q "^ *\"$PRESET\""; then
  use_preset=1
fi
# preset_field <cacheVariable or "binaryDir">: value from CMakePresets.json (no inheritance).
preset_field() {
  /usr/bin/python3 - "$PRESET" "$1" "$ROOT" <<'PY' 2>/dev/null || true
import json, sys
name, field, root = sys.argv[1:4]
for p in json.load(open("CMakePresets.json")).get("configurePresets", []):
    if p.get("name") == name:
        v = p.get(field) if field == "binaryDir" else p.get("cacheVariables", {}).get(field)
        if isinstance(v, dict): v = v.get("value")
        if v: print(str(v).replace("${sourceDir}", root).replace("${presetName}", name))
PY
}
if [[ $use_preset -eq 1 ]]; then
  BUILD_DIR=${EDGEPOSE_CROSS_BUILD_DIR:-$(preset_field binaryDir)}
fi
BUILD_DIR=${BUILD_DIR:-${EDGEPOSE_CROSS_BUILD_DIR:-build/aarch64}}

# Sysroot or multiarch.
if [[ -z "${EDGEPOSE_SYSROOT:-}" ]]; then
  want_sysroot=0
  case "$SYSROOT_MODE" in
    sysroot) want_sysroot=1 ;;
    multiarch) ;;
    *) echo "error: EDGEPOSE_CROSS_SYSROOT=$SYSROOT_MODE (expected multiarch or sysroot)"; exit 2 ;;
  esac
  if [[ $want_sysroot -eq 1 ]]; then
    export EDGEPOSE_SYSROOT="$ROOT/build/sysroot-aarch64"
    phase sysroot "$ROOT/tools/cross/make_sysroot_aarch64.sh" "$EDGEPOSE_SYSROOT"
  fi
fi
SYSROOT_ARGS=()
if [[ -n "${EDGEPOSE_SYSROOT:-}" ]]; then
  SYSROOT_ARGS=(-DEDGEPOSE_SYSROOT="$EDGEPOSE_SYSROOT")
  echo "target libraries: sysroot $EDGEPOSE_SYSROOT"
else
  echo "target libraries: Debian multiarch (/usr/lib/aarch64-linux-gnu)"
fi
if [[ -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  GEN=()  # a generator already cached is kept
  cached=$(sed -n 's/^EDGEPOSE_SYSROOT:PATH=//p' "$BUILD_DIR/CMakeCache.txt")
  if [[ "$cached" != "${EDGEPOSE_SYSROOT:-}" ]]; then
    echo "note: $BUILD_DIR was configured for sysroot '${cached}'; starting it afresh"
    rm -rf "$BUILD_DIR"
  fi
fi

if [[ $use_preset -eq 1 ]]; then
  phase configure cmake --preset "$PRESET" -B "$BUILD_DIR" "${SYSROOT_ARGS[@]}" "$@"
else
  [[ "$PRESET" == none ]] || echo "note: no configure preset '$PRESET'; using the toolchain file"
  phase configure cmake -S . -B "$BUILD_DIR" "${GEN[@]}" \
    -DCMAKE_TOOLCHAIN_FILE="$ROOT/toolchains/aarch64-linux-gnu.cmake" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "${SYSROOT_ARGS[@]}" "$@"
fi

# The emulator must be set, else tests (and gtest_discover_tests) cannot run.
qemu=$(sed -n 's/^EDGEPOSE_QEMU_AARCH64:FILEPATH=//p' "$BUILD_DIR/CMakeCache.txt" 2>/dev/null || true)
if [[ -z "$qemu" || "$qemu" == *NOTFOUND ]]; then
  echo "error: qemu-aarch64-static not found by the toolchain file (CMAKE_CROSSCOMPILING_EMULATOR unset)"
  exit 1
fi

# ---- build --------------------------------------------------------------------------------
phase build cmake --build "$BUILD_DIR" -j "$JOBS"

# ---- test ---------------------------------------------------------------------------------
present=$(ctest --test-dir "$BUILD_DIR" --print-labels 2>/dev/null | sed -n 's/^  *//p' | tr '\n' ' ')
echo "labels in tree: ${present:-none}"
if ! ctest --test-dir "$BUILD_DIR" -N -L "$LABELS" | grep -q 'Total Tests: [1-9]'; then
  echo "error: no tests with labels matching $LABELS"
  exit 1
fi
phase test ctest --test-dir "$BUILD_DIR" -L "$LABELS" -j "$JOBS" --output-on-failure --timeout 300
