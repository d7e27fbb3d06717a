#!/bin/sh
# Faces with one hole: O-grid against four blocks (sg-block --hole-blocks), on a plate with a round
# hole (bench_block_shapes) and on exhaust.stp's two hole faces (patches 34, 40). Prints, per case
# and rule: blocks on the hole faces, edges reported more than 2x off target (whole model), cells
# folded in (u,v) and in space, min scaled Jacobian and max equiangle skew of the hole faces' grids.
# Usage: bench/block/holes.sh [BUILD_DIR] [SPACING]   (defaults: build, 2)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$(cd "${1:-$root/build}" && pwd)/bin
H=${2:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/bench_block_shapes" "$work/plate.step" >/dev/null
"$bin/sg-import" "$work/plate.step" -o "$work/plate.nurbs.json" 2>/dev/null
"$bin/sg-import" "$root/../shared/cad/exhaust.stp" -o "$work/exhaust.nurbs.json" 2>/dev/null
printf '%-8s %-7s %7s %8s %7s %8s %8s\n' case rule blocks off2x folded minsJac maxeqsk
for case in plate exhaust; do
  p=$work/$case.nurbs.json
  for rule in o-grid four; do
    b=$work/$case-$rule.blocks.json
    "$bin/sg-block" "$p" --spacing "$H" -o "$b" --hole-blocks "$rule" 2>"$work/err" >/dev/null
    off=$(grep -c 'warning' "$work/err" || true)
    "$bin/sg-tfi" "$p" --blocks "$b" --all -o "$work/$case-$rule" >/dev/null 2>&1
    grids=$(/usr/bin/python3 -c "
import json, sys
f = json.load(open(sys.argv[1]))
holes = {p['id'] for p in json.load(open(sys.argv[2]))['patches'] if len(p['loops']) == 2}
print(' '.join(sys.argv[3] + '/' + b['name'] + '.tfi.sgrid' for b in f['blocks'] if b['patch'] in holes))
" "$b" "$p" "$work/$case-$rule")
    set -- $grids
    summary=$("$bin/sg-quality" "$@" --summary | /usr/bin/python3 -c "
import sys
rows = [l.split() for l in sys.stdin.readlines()[1:] if l.strip()]
num = lambda x: float(x) if x not in ('-', 'nan') else None
print(len(rows), sum(int(r[2]) for r in rows),
      '%.3f' % min(num(r[4]) for r in rows if num(r[4]) is not None),
      '%.3f' % max(num(r[5]) for r in rows if num(r[5]) is not None))")
    set -- $summary
    printf '%-8s %-7s %7s %8s %7s %8s %8s\n' "$case" "$rule" "$1" "$off" "$2" "$3" "$4"
  done
done
