#!/usr/bin/python3
"""Side by side, one run: sg-smooth's default run against Gmsh's transfinite mesh with 100
smoothing sweeps, on the badly-parametrized sample at 65^2..513^2 (issue 17).

Ours: the wall time of the sg-smooth process (start-up and file I/O included) and its CPU time;
Gmsh's: its in-process mesh.generate time (gmsh_transfinite.py, Mesh.Smoothing 100). Each size
is run `--repeat` times and the fastest run of each is kept (the machine is shared).

Usage: bench/gmsh/speed.py [--bin build/bin] [--sizes 65,129,257,513] [--repeat 3] [--work DIR]
                           [--threads N]
Prints a Markdown table with the ratio ours / Gmsh and our CPU time per node, and the load
average before and after (the machine is shared: say it with the figures). Under
`chrt -f 1` both run at real-time priority, out of the other jobs' way.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def timed(cmd):
    """(completed process, wall seconds, CPU seconds of the child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p, wall, cpu


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(HERE, "..", "..", "build", "bin"))
    ap.add_argument("--sizes", default="65,129,257,513")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--work", default=None)
    ap.add_argument("--threads", type=int, default=0, help="sg-smooth --threads (0: its default)")
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="sg-speed-")
    os.makedirs(work, exist_ok=True)
    tool = lambda name: os.path.join(args.bin, name)
    step = os.path.join(work, "bp.step")
    patches = os.path.join(work, "bp.nurbs.json")
    timed([tool("sg-sample"), "badly-parametrized", "-o", step])
    timed([tool("sg-import"), step, "-o", patches])
    print("load average %s" % " ".join(open("/proc/loadavg").read().split()[:3]))
    print("| nodes | sg-smooth wall (s) | sg-smooth CPU (s) | CPU per node (us) | cycles | "
          "Gmsh 100 sweeps (s) | ours / Gmsh |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for n in (int(s) for s in args.sizes.split(",")):
        tfi = os.path.join(work, "tfi%d.sgrid" % n)
        timed([tool("sg-tfi"), patches, "--patch", "1", "--size", "%dx%d" % (n, n), "-o", tfi])
        ours, gmsh = [], []
        cycles = "?"
        for _ in range(args.repeat):
            p, wall, cpu = timed([tool("sg-smooth"), patches, tfi, "-o",
                                  os.path.join(work, "ell%d.sgrid" % n), "--verbose",
                                  "--threads", str(args.threads)])
            ours.append((wall, cpu))
            for word in p.stderr.split("after ")[1:2]:
                cycles = word.split()[0]
            g, _, _ = timed(["/usr/bin/python3", os.path.join(HERE, "gmsh_transfinite.py"), step,
                             "--face", "1", "--size", "%dx%d" % (n, n), "--smoothing", "100",
                             "-o", os.path.join(work, "gmsh%d.sgrid" % n)])
            status = json.loads(g.stdout.strip().splitlines()[-1])
            if status.get("status") != "ok":
                raise RuntimeError("gmsh %d: %s" % (n, status.get("status")))
            gmsh.append(status["seconds"])
        wall, cpu = min(ours)
        theirs = min(gmsh)
        print("| %dx%d | %.3f | %.3f | %.2f | %s | %.3f | %.2f |" % (
            n, n, wall, cpu, 1e6 * cpu / (n * n), cycles, theirs, wall / theirs))
    print("load average %s" % " ".join(open("/proc/loadavg").read().split()[:3]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
