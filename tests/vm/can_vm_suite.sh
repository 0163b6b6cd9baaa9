#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Runs inside the CAN VM (tests/vm/run_in_can_vm.sh): records vcan0 with candump while the sink
# publishes, then the SocketCanBus tests and the live-bus contract on vcan0.
#   can_vm_suite.sh VCAN_TEST_BINARY CONTRACT_BINARY OUT_DIR
# Writes OUT_DIR/candump.log; exits non-zero when any part failed.
vcan_bin="$1"; contract_bin="$2"; out="$3"
mkdir -p "$out"
stdbuf -oL candump -L vcan0 > "$out/capture.log" &
dump=$!
# Under software emulation on a loaded host candump may take seconds to bind: send a marker
# frame (id 7FF, unused by the sink) until the capture shows it, then publish.
tries=0
until grep -q " 7FF#" "$out/capture.log" 2>/dev/null || [ "$tries" -ge 150 ]; do
  cansend vcan0 7FF#00
  sleep 0.2
  tries=$((tries + 1))
done
"$vcan_bin" --gtest_filter='CanPoseSinkOnVcan.*'; r1=$?
sleep 1
kill "$dump"
grep -v " 7FF#" "$out/capture.log" > "$out/candump.log"
# The remaining tests take vcan0 down (candump would exit), so they run after the capture.
"$vcan_bin" --gtest_filter='-CanPoseSinkOnVcan.*'; r2=$?
EDGEPOSE_REQUIRE_VCAN=1 "$contract_bin" --gtest_filter='*socketcan*'; r3=$?
echo "can_vm_suite: sink $r1, socketcan $r2, contract $r3"
[ "$r1" = 0 ] && [ "$r2" = 0 ] && [ "$r3" = 0 ]
