#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Both bin-picking methods on one simulated cell (not in CI): renders a training and a test set,
# trains the paper's regression, locates the test set with it and with the PnP estimator, and
# scores both against the renderer's exact poses (binpick_compare.py). Takes a few minutes.
# Usage: tools/bench/run_binpick_compare.sh [OUT_DIR] [TRAIN_COUNT] [TEST_COUNT]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
edgepose="$here/../../build/host-sim/tools/edgepose/edgepose"
out="${1:-/tmp/binpick-compare}"; train="${2:-100}"; test="${3:-40}"
mkdir -p "$out" && cd "$out"
"$edgepose" binpick render --out train --count "$train" --seed 1 >/dev/null
"$edgepose" binpick render --out test --count "$test" --seed 2 >/dev/null
"$edgepose" binpick train --images train --labels train/labels.csv --out model.json --select both
"$edgepose" binpick locate --method regression --model model.json --camera test/K.yaml --cell test/cell.yaml \
  test/img_*.png --json >regression.jsonl
"$edgepose" binpick locate --method pnp --camera test/K.yaml test/img_*.png --json >pnp.jsonl
/usr/bin/python3 "$here/binpick_compare.py" test regression.jsonl pnp.jsonl
