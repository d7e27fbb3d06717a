#!/bin/sh
# Model-level grids (sg-block + sg-tfi --blocks --all) next to today's per-face sg-tfi --all, on
# real CAD models from ../shared/cad. Prints one table row per model (see README.md).
# Usage: bench/block/run.sh [BUILD_DIR] [SPACING]   (defaults: build, 5)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$(cd "${1:-$root/build}" && pwd)/bin
H=${2:-5}
shared=$root/../shared/cad
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
now() { date +%s.%N; }
printf '%-16s %6s %6s %6s %8s %9s %9s %8s %8s %8s %8s %8s %8s\n' model faces cover blocks block_s tfiblk_s tfiface_s iface match mat_cad face_mat minsJac maxeqsk
for m in exhaust k1_alias_nurbs s1_revolutions cornetta; do
  p=$work/$m.nurbs.json
  "$bin/sg-import" "$shared/$m.stp" -o "$p" 2>/dev/null
  t0=$(now)
  "$bin/sg-block" "$p" --spacing "$H" -o "$work/$m.blocks.json" --skip-unsupported -v \
    >"$work/$m.block.txt" 2>"$work/$m.block.err"
  t1=$(now)
  "$bin/sg-tfi" "$p" --blocks "$work/$m.blocks.json" --all -o "$work/$m.blk" >/dev/null 2>&1
  t2=$(now)
  "$bin/sg-tfi" "$p" --all --size 41x21 -o "$work/$m.face" >/dev/null 2>&1 || true
  t3=$(now)
  faces=$(/usr/bin/python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['patches']))" "$p")
  covered=$(sed -n 's/^\([0-9]*\) faces -> \([0-9]*\) blocks.*/\1/p' "$work/$m.block.txt")
  blocks=$(sed -n 's/^\([0-9]*\) faces -> \([0-9]*\) blocks.*/\2/p' "$work/$m.block.txt")
  iface=$(/usr/bin/python3 "$here/interfaces.py" "$work/$m.blocks.json" "$work/$m.blk" | cut -d' ' -f3)
  match=$(/usr/bin/python3 "$here/match.py" 1e-3 "$work/$m.blk"/*.sgrid | cut -d' ' -f3)
  match_cad=$(/usr/bin/python3 "$here/match.py" --patches "$p" 1e-3 "$work/$m.blk"/*.sgrid | cut -d' ' -f3)
  face_match=$(/usr/bin/python3 "$here/match.py" --within 1e-6 1e-3 "$work/$m.face"/*.sgrid | cut -d' ' -f3)
  quality=$("$bin/sg-quality" "$work/$m.blk"/*.sgrid --summary | /usr/bin/python3 -c "
import sys
def num(x):
    try: return float(x)
    except ValueError: return None
rows = [l.split() for l in sys.stdin.readlines()[1:] if l.strip()]
sj = [num(r[4]) for r in rows if num(r[4]) is not None]
sk = [num(r[5]) for r in rows if num(r[5]) is not None]
print('%.3f %.3f' % (min(sj), max(sk)))")
  printf '%-16s %6s %6s %6s %8.2f %9.2f %9.2f %8s %8s %8s %8s %8s %8s\n' "$m" "$faces" "$covered" \
    "$blocks" "$(echo "$t1 - $t0" | bc)" "$(echo "$t2 - $t1" | bc)" "$(echo "$t3 - $t2" | bc)" \
    "$iface" "$match" "$match_cad" "$face_match" $quality
done
