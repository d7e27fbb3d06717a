#!/usr/bin/python3
"""sg-smooth binaries run alternately on the badly-parametrized sample (issue 17): for each size
and thread count, `--rounds` rounds of one run of each binary, then the fastest wall time (with
its CPU time) and the median wall time of each. Alternating puts every binary under the same
load on a shared machine; `chrt -f 1` in front runs them all at real-time priority.

Usage: bench/gmsh/interleave.py NAME=SG_SMOOTH[,NAME=SG_SMOOTH...] [--bin build/bin]
           [--sizes 65,129,257,513] [--threads 2,1] [--rounds 5] [--work DIR]
(--bin: where sg-sample, sg-import and sg-tfi are, to make the sample's grids.)
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from speed import HERE, timed  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binaries", help="NAME=PATH,NAME=PATH,...")
    ap.add_argument("--bin", default=os.path.join(HERE, "..", "..", "build", "bin"))
    ap.add_argument("--sizes", default="65,129,257,513")
    ap.add_argument("--threads", default="2,1")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--work", default=None)
    args = ap.parse_args()
    binaries = [spec.split("=", 1) for spec in args.binaries.split(",")]
    work = args.work or tempfile.mkdtemp(prefix="sg-interleave-")
    os.makedirs(work, exist_ok=True)
    tool = lambda name: os.path.join(args.bin, name)
    step, patches = os.path.join(work, "bp.step"), os.path.join(work, "bp.nurbs.json")
    timed([tool("sg-sample"), "badly-parametrized", "-o", step])
    timed([tool("sg-import"), step, "-o", patches])
    print("load average %s" % " ".join(open("/proc/loadavg").read().split()[:3]))
    print("| nodes | threads | " + " | ".join("%s wall (CPU), median (s)" % n for n, _ in binaries)
          + " |")
    print("| --- | ---: |" + " ---: |" * len(binaries))
    for n in (int(s) for s in args.sizes.split(",")):
        tfi = os.path.join(work, "tfi%d.sgrid" % n)
        timed([tool("sg-tfi"), patches, "--patch", "1", "--size", "%dx%d" % (n, n), "-o", tfi])
        for threads in args.threads.split(","):
            runs = {name: [] for name, _ in binaries}
            for _ in range(args.rounds):
                for name, path in binaries:
                    out = os.path.join(work, "%s%d.sgrid" % (name, n))
                    _, wall, cpu = timed([path, patches, tfi, "-o", out, "--threads", threads])
                    runs[name].append((wall, cpu))
            cells = []
            for name, _ in binaries:
                wall, cpu = min(runs[name])
                median = sorted(w for w, _ in runs[name])[len(runs[name]) // 2]
                cells.append("%.3f (%.3f), %.3f" % (wall, cpu, median))
            print("| %dx%d | %s | %s |" % (n, n, threads, " | ".join(cells)), flush=True)
    print("load average %s" % " ".join(open("/proc/loadavg").read().split()[:3]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
