#!/bin/sh
# sg-smooth --blocks, shared sides held vs --bc shared=floating (issue 15 item 1), on the sewn
# sample rocket (as sg-block makes it, and with its nose-body circle clustered) and on
# exhaust.stp: prints sg-smooth's -v summary (blocks, floating nodes, outer iterations, time,
# junction angles) and sg-quality --blocks' model line (unmatched interface nodes) for each run.
# Usage: bench/model/floating.sh [BIN (build/bin)] [SHARED (../shared)]. Figures: docs/method.md.
set -e
BIN=$(cd "${1:-build/bin}" && pwd)
SHARED=${2:-../shared}
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
run() { # NAME PATCHES BLOCKS OPTIONS...
  name=$1 patches=$2 blocks=$3
  shift 3
  echo "== $name: $*"
  "$BIN/sg-smooth" "$patches" --blocks "$blocks" "$W/$name-tfi"/*.tfi.sgrid -o "$W/$name-out" -v \
    "$@" 2>&1 | grep -E "blocks, |no grid" || true
  if [ -d "$W/$name-out" ]; then
    "$BIN/sg-quality" --blocks "$blocks" "$W/$name-out"/*.sgrid --summary 2>&1 | grep '^model' || true
    rm -rf "$W/$name-out"
  fi
}
model() { # NAME STEP SPACING [SG-BLOCK OPTIONS]
  name=$1 step=$2 spacing=$3
  shift 3
  "$BIN/sg-import" "$step" -o "$W/$name.nurbs.json" 2>/dev/null
  "$BIN/sg-block" "$W/$name.nurbs.json" --spacing "$spacing" --skip-unsupported \
    -o "$W/$name.blocks.json" "$@" 2>/dev/null
  "$BIN/sg-tfi" "$W/$name.nurbs.json" --blocks "$W/$name.blocks.json" --all -o "$W/$name-tfi" \
    >/dev/null
}
"$BIN/sg-sample" rocket -o "$W/rocket.step"
model rocket "$W/rocket.step" 4
model rocket-tanh "$W/rocket.step" 4 --dist 3=tanh:first=1
for name in rocket rocket-tanh; do
  for controls in blend none; do
    run $name "$W/rocket.nurbs.json" "$W/$name.blocks.json" --control $controls
    run $name "$W/rocket.nurbs.json" "$W/$name.blocks.json" --control $controls --bc shared=floating
  done
done
if [ -f "$SHARED/cad/exhaust.stp" ]; then
  model exhaust "$SHARED/cad/exhaust.stp" 8
  for turn in 30 10; do
    run exhaust "$W/exhaust.nurbs.json" "$W/exhaust.blocks.json" --max-turn $turn
    run exhaust "$W/exhaust.nurbs.json" "$W/exhaust.blocks.json" --max-turn $turn \
      --bc shared=floating --max-outer 500
  done
else
  echo "exhaust.stp: SKIPPED ($SHARED/cad/exhaust.stp is missing)"
fi
