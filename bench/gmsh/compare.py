#!/usr/bin/python3
"""Side by side: Gmsh's transfinite grid (Mesh.Smoothing 0 and 100) against surfgrid's TFI and
elliptic grids on the same faces with the same node counts, all measured by sg-quality.

Usage: bench/gmsh/compare.py [--bin build/bin] [--shared ../shared] [--size 61x41] [--work DIR]
Prints a Markdown table: wall time, minimum scaled Jacobian, maximum skew, mean and maximum
orthogonality deviation (degrees), and the ratios of our elliptic grid to Gmsh's smoothed one.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def run(cmd):
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p, time.perf_counter() - start


def quality(bin_dir, grid):
    p, _ = run([os.path.join(bin_dir, "sg-quality"), grid, "--json", "-"])
    if p.returncode not in (0, 3):
        raise RuntimeError("sg-quality %s: %s" % (grid, p.stderr.strip()))
    g = json.loads(p.stdout)["grids"][0]
    m = g["metrics"]
    return {"min_sj": m["scaled_jacobian"]["min"], "max_skew": m["skew"]["max"],
            "mean_orth": m["orthogonality"]["mean"], "max_orth": m["orthogonality"]["max"],
            "folded": g["folded"]["count"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(HERE, "..", "..", "build", "bin"))
    ap.add_argument("--shared", default=os.path.join(HERE, "..", "..", "..", "shared"))
    ap.add_argument("--size", default="61x41")
    ap.add_argument("--work", default=None)
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="sg-gmsh-")
    os.makedirs(work, exist_ok=True)
    b = args.bin

    def tool(name, *rest):
        p, seconds = run([os.path.join(b, name)] + list(rest))
        if p.returncode != 0:
            raise RuntimeError("%s %s: %s" % (name, " ".join(rest), p.stderr.strip()))
        return seconds

    cases = []
    for sample in ("badly-parametrized", "periodic"):
        step = os.path.join(work, sample + ".step")
        tool("sg-sample", sample, "-o", step)
        cases.append((sample + " (sg-sample)", step, 1))
    # A C1 rational revolution from CAD-like data: the rocket body (a cylinder, knots every 90 deg).
    step = os.path.join(work, "rocket.step")
    tool("sg-sample", "rocket", "-o", step)
    cases.append(("rocket body (sg-sample rocket face 2)", step, 2))
    cases.append(("wing_c172 face 1 (B-spline)",
                  os.path.join(args.shared, "cad", "wing_c172_pygeo_fixed.igs"), 1))
    cases.append(("exhaust face 4 (B-spline)", os.path.join(args.shared, "cad", "exhaust.stp"), 4))

    rows = []
    for label, model, face in cases:
        stem = os.path.join(work, "case%d" % len(rows))
        patches = stem + ".nurbs.json"
        tool("sg-import", model, "-o", patches, "--faces", str(face))
        pid = json.load(open(patches))["patches"][0]["id"]
        results = {}
        t = tool("sg-tfi", patches, "--patch", str(pid), "--size", args.size, "-o", stem + ".tfi.sgrid")
        results["surfgrid TFI"] = (t, quality(b, stem + ".tfi.sgrid"))
        t2 = tool("sg-smooth", patches, stem + ".tfi.sgrid", "-o", stem + ".ell.sgrid")
        results["surfgrid elliptic"] = (t + t2, quality(b, stem + ".ell.sgrid"))
        # The same solver with the other two ways to keep a good TFI grid's orthogonality: control
        # functions from the initial grid, and sliding (orthogonal) sides instead of Dirichlet.
        for name, extra, suffix in (("surfgrid elliptic --control initial", ["--control", "initial"], "init"),
                                    ("surfgrid elliptic --bc all=orthogonal", ["--bc", "all=orthogonal"], "orth")):
            out = "%s.%s.sgrid" % (stem, suffix)
            try:
                t3 = tool("sg-smooth", patches, stem + ".tfi.sgrid", "-o", out, *extra)
                results[name] = (t + t3, quality(b, out))
            except RuntimeError as e:
                results[name] = (None, "failed: " + str(e).splitlines()[-1][-120:])
        for smoothing in (0, 100):
            out = "%s.gmsh%d.sgrid" % (stem, smoothing)
            p, _ = run(["/usr/bin/python3", os.path.join(HERE, "gmsh_transfinite.py"), model,
                        "--face", str(face), "--size", args.size, "--smoothing", str(smoothing),
                        "-o", out])
            status = json.loads(p.stdout.strip().splitlines()[-1]) if p.stdout.strip() else {
                "status": "crashed: " + p.stderr.strip().splitlines()[-1]}
            name = "Gmsh Smoothing %d" % smoothing
            if status.get("status") == "ok":
                results[name] = (status["seconds"], quality(b, out))
            else:
                results[name] = (None, status["status"])
        rows.append((label, results))

    print("| face | grid | seconds | min scaled Jacobian | max skew | mean orth. dev. (deg) | "
          "max orth. dev. (deg) | folded |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for label, results in rows:
        for name, (seconds, q) in results.items():
            if isinstance(q, str):
                print("| %s | %s | - | %s | | | | |" % (label, name, q))
                continue
            print("| %s | %s | %.3f | %.4f | %.4f | %.3f | %.3f | %d |" % (
                label, name, seconds, q["min_sj"], q["max_skew"], q["mean_orth"], q["max_orth"],
                q["folded"]))
    print()
    print("Ratios, surfgrid elliptic / Gmsh Smoothing 100 (max skew, max orth. dev.; < 1 is better):")
    for label, results in rows:
        ours = results["surfgrid elliptic"][1]
        theirs = results["Gmsh Smoothing 100"][1]
        if isinstance(theirs, str):
            print("- %s: Gmsh made no grid (%s)" % (label, theirs))
            continue
        print("- %s: skew %.3g, orthogonality %.3g" % (
            label, ours["max_skew"] / max(theirs["max_skew"], 1e-300),
            ours["max_orth"] / max(theirs["max_orth"], 1e-300)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
