#!/bin/sh
# Large inputs (issue 10; not a ctest test): a 2000x2000 grid through sg-smooth, sg-quality and
# sg-export, and 10^6 points through sg-fit. Prints one table row per run: wall time, CPU time
# and peak resident memory from /usr/bin/time -v, and the exit code. The table goes into
# docs/robustness.md. Usage: tests/cli/large-inputs.sh BUILD_DIR [WORK_DIR]
# Environment: SG_TIME_LIMIT (seconds per run, default 1200; a killed run shows exit 137).
set -u
bin=$(cd "${1:?usage: large-inputs.sh BUILD_DIR [WORK_DIR]}" && pwd)/bin
work=${2:-$(mktemp -d /tmp/sg-large-XXXXXX)}
limit=${SG_TIME_LIMIT:-1200}
mkdir -p "$work"
cd "$work" || exit 1
echo "| step | command | exit | wall s | CPU s | peak RSS MB | output MB |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
run() { # run NAME OUTPUT COMMAND...
  name=$1 out=$2
  shift 2
  rm -f time.log
  # time inside timeout, so that it measures the tool (a killed run has no figures)
  timeout -s KILL "$limit" /usr/bin/time -v -o time.log "$@" >run.out 2>run.err
  code=$?
  [ -s time.log ] || echo "Elapsed (wall clock) time (h:mm:ss or m:ss): $limit" >time.log
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' time.log |
    awk -F: '{ s = 0; for (i = 1; i <= NF; i++) s = s * 60 + $i; printf "%.1f", s }')
  cpu=$(awk -F': ' '/User time|System time/ { s += $2 } END { printf "%.1f", s }' time.log)
  rss=$(awk -F': ' '/Maximum resident set size/ { printf "%.0f", $2 / 1024 }' time.log)
  size=$( [ -e "$out" ] && du -m "$out" | cut -f1 || echo -)
  cmd=$(echo "$*" | sed "s|$bin/||g")
  echo "| $name | \`$cmd\` | $code | $wall | $cpu | $rss | $size |"
  [ "$code" -eq 0 ] || sed 's/^/    stderr: /' run.err | head -3 >&2
}
"$bin/sg-sample" concave-convex -o cc.nurbs.json || exit 1
run tfi g.sgrid "$bin/sg-tfi" cc.nurbs.json --patch 1 --size 2000x2000 -o g.sgrid
# A few multigrid cycles give the peak memory (allocated up front); the default run to 1e-10
# takes longer than the time limit on 2 loaded cores (see docs/robustness.md).
run smooth-3-cycles e3.sgrid "$bin/sg-smooth" cc.nurbs.json g.sgrid -o e3.sgrid --max-iterations 3 --keep-failed
run quality q.json "$bin/sg-quality" g.sgrid --json q.json
run quality-2 q2.json "$bin/sg-quality" g.sgrid --surface cc.nurbs.json --json q2.json --csv q2.csv
run export-plot3d g.x "$bin/sg-export" g.sgrid --format plot3d -o g.x
run export-vts g.vts "$bin/sg-export" g.sgrid --format vts -o g.vts
run export-cgns g.cgns "$bin/sg-export" g.sgrid --format cgns -o g.cgns
run sample-cloud p.xyz "$bin/sg-sample" cloud concave-convex --count 1000000 --noise 0.01 -o p.xyz
run fit fit.nurbs.json "$bin/sg-fit" p.xyz -o fit.nurbs.json
run smooth e.sgrid "$bin/sg-smooth" cc.nurbs.json g.sgrid -o e.sgrid
echo "work directory: $work"
