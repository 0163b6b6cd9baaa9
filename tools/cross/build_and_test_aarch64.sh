#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Cross-build edgepose for aarch64 and run its tests under qemu-user.
#
#   tools/cross/build_and_test_aarch64.sh [extra cmake configure args...]
#
# Phases (each timed): setup (tools/cross/setup_aarch64.sh), configure, build, test.
# Configures with the `jetson-orin` preset when CMakePresets.json has it, else with
# toolchains/aarch64-linux-gnu.cmake directly; the build tree is build/aarch64 either way.
# Tests: ctest labels unit, contract and alloc (those that exist), run through
# CMAKE_CROSSCOMPILING_EMULATOR.
#
# Environment:
#   EDGEPOSE_SKIP_SETUP=1        do not run the installer
#   EDGEPOSE_CROSS_PRESET=name   configure preset (default jetson-orin; "none" = toolchain only)
#   EDGEPOSE_CROSS_BUILD_DIR=dir build tree (default build/aarch64)
#   EDGEPOSE_CROSS_LABELS=regex  ctest -L regex (default ^(unit|contract|alloc)$)
#   EDGEPOSE_SYSROOT=dir         optional arm64 sysroot (see the toolchain file)
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$ROOT"
BUILD_DIR=${EDGEPOSE_CROSS_BUILD_DIR:-build/aarch64}
PRESET=${EDGEPOSE_CROSS_PRESET:-jetson-orin}
LABELS=${EDGEPOSE_CROSS_LABELS:-'^(unit|contract|alloc)$'}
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
if [[ $use_preset -eq 1 ]]; then
  # Command-line -B overrides the preset's binaryDir; a generator already cached is kept.
  if [[ -f "$BUILD_DIR/CMakeCache.txt" ]]; then GEN=(); fi
  phase configure cmake --preset "$PRESET" -B "$BUILD_DIR" "$@"
else
  [[ "$PRESET" == none ]] || echo "note: no configure preset '$PRESET'; using the toolchain file"
  if [[ -f "$BUILD_DIR/CMakeCache.txt" ]]; then GEN=(); fi
  phase configure cmake -S . -B "$BUILD_DIR" "${GEN[@]}" \
    -DCMAKE_TOOLCHAIN_FILE="$ROOT/toolchains/aarch64-linux-gnu.cmake" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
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
