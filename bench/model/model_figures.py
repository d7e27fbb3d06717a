#!/usr/bin/python3
"""Whole-model figures (issue 15): each model through sg-import, sg-block, sg-tfi --blocks,
sg-smooth, sg-quality --blocks and sg-export --blocks, timed stage by stage, with the model
figures of sg-quality's JSON before and after smoothing and what cgnscheck says of the CGNS.

  bench/model/model_figures.py [--bin build/bin] [--shared ../shared] [--jobs 2] [--causes]
                               [--floating]

Prints one table row per model. With --floating the smoothing step is one
`sg-smooth --blocks ... --bc shared=floating` run per model (its CAD edges float, its cuts move)
instead of one sg-smooth per block. With --causes, then where each model's spacing jumps come from
(jump_causes.py on its TFI grids). Run by hand (not a test): it grids whole real models.
"""
import argparse, csv, io, json, os, subprocess, sys, tempfile, time
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import jump_causes  # noqa: E402

MODELS = [  # name, STEP source (None: the sample), spacing H (mm)
    ("rocket", None, 4.0),
    ("exhaust", "cad/exhaust.stp", 8.0),
    ("k1_alias_nurbs", "cad/k1_alias_nurbs.stp", 10.0),
    ("cone_sphere_catia", "cad/cone_sphere_catia.stp", 10.0),
]


def run(cmd, check=True):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if check and r.returncode != 0:
        raise RuntimeError(" ".join(cmd) + "\n" + r.stderr)
    return r


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def quality(bin_dir, blocks, grids):
    with tempfile.NamedTemporaryFile(suffix=".csv") as csv_file:
        r = run([f"{bin_dir}/sg-quality", "--blocks", blocks, *grids, "--json", "-",
                 "--csv", csv_file.name], check=False)
        if r.returncode not in (0, 3):
            raise RuntimeError(r.stderr)
        growth = [float(row["growth_ratio"]) for row in csv.DictReader(open(csv_file.name))]
    j = json.loads(r.stdout)
    # How many cells grow by more than 1.3 and 2 (the neighbours across interfaces included).
    m_growth = {"above 1.3": sum(g > 1.3 for g in growth), "above 2": sum(g > 2 for g in growth)}
    m = j["model"]
    # Grids whose cells are all degenerate (a pole's fan) have no finite value: left out.
    sjac = min(g["metrics"]["scaled_jacobian"]["min"] for g in j["grids"]
               if g["metrics"]["scaled_jacobian"]["min"] is not None)
    skew = max(g["metrics"]["equiangle_skew"]["max"] for g in j["grids"]
               if g["metrics"]["equiangle_skew"]["max"] is not None)
    nodes = sum(g["ni"] * g["nj"] for g in j["grids"])
    folded = sum(g["folded"]["count"] for g in j["grids"])
    m.update({"growth " + k: v for k, v in m_growth.items()})
    return m, sjac, skew, nodes, folded


def model_row(args, name, source, spacing, work):
    b = args.bin
    d = os.path.join(work, name)
    os.makedirs(d)
    step = os.path.join(d, name + ".step")
    if source is None:
        run([f"{b}/sg-sample", name, "-o", step])
    else:
        step = os.path.join(args.shared, source)
    patches, blocks = os.path.join(d, "m.nurbs.json"), os.path.join(d, "m.blocks.json")
    _, t_import = timed(lambda: run([f"{b}/sg-import", step, "-o", patches]))
    _, t_block = timed(lambda: run([f"{b}/sg-block", patches, "--spacing", str(spacing),
                                     "--skip-unsupported", "-o", blocks]))
    grids = os.path.join(d, "grids")
    _, t_tfi = timed(lambda: run([f"{b}/sg-tfi", patches, "--blocks", blocks, "--all", "-o", grids]))
    tfi = sorted(os.path.join(grids, f) for f in os.listdir(grids) if f.endswith(".tfi.sgrid"))
    before = quality(b, blocks, tfi)
    if args.causes:
        text = io.StringIO()
        jump_causes.causes(blocks, grids, out=text)
        args.cause_text.append(f"{name} (TFI):\n" + text.getvalue())

    def smooth(g):
        out = g.replace(".tfi.sgrid", ".ell.sgrid")
        r = run([f"{b}/sg-smooth", patches, g, "-o", out], check=False)
        return out if r.returncode == 0 else None

    def smooth_floating():
        out = os.path.join(d, "floating")
        r = run([f"{b}/sg-smooth", patches, "--blocks", blocks, *tfi, "-o", out,
                 "--bc", "shared=floating"], check=False)
        if r.returncode != 0:
            print(f"{name}: {r.stderr.strip()}", file=sys.stderr)
            return [None] * len(tfi)
        return [os.path.join(out, os.path.basename(g)) for g in tfi]

    if args.floating:
        smoothed, t_smooth = timed(smooth_floating)
    else:
        with ThreadPoolExecutor(args.jobs) as pool:
            smoothed, t_smooth = timed(lambda: list(pool.map(smooth, tfi)))
    failed = sum(1 for s in smoothed if s is None)
    ell = [s if s else g for s, g in zip(smoothed, tfi)]  # a refused block keeps its TFI grid
    after, t_quality = timed(lambda: quality(b, blocks, ell))
    cgns = os.path.join(d, "m.cgns")
    _, t_export = timed(lambda: run([f"{b}/sg-export", "--blocks", blocks, *ell, "--format", "cgns",
                                      "-o", cgns]))
    check = run(["cgnscheck", "-w", "2", cgns], check=False).stdout.splitlines()
    said = sorted({l.strip() for l in check if l.strip().startswith(("ERROR", "WARNING"))})
    bj = json.load(open(blocks))
    return {
        "model": name, "faces": len({x["patch"] for x in bj["blocks"]}) + len(bj.get("skipped", [])),
        "blocks": len(bj["blocks"]), "skipped": len(bj.get("skipped", [])), "nodes": after[3],
        "interface nodes": after[0]["interface_nodes"],
        "unmatched TFI": before[0]["unmatched"], "unmatched smoothed": after[0]["unmatched"],
        "holes TFI": before[0]["undeclared_free_edges"],
        "min sJac TFI": before[1], "min sJac smoothed": after[1],
        "max skew TFI": before[2], "max skew smoothed": after[2], "folded smoothed": after[4],
        "smooth refused": failed,
        "max growth": after[0]["max_growth_ratio"], "max jump": after[0]["max_interface_jump"],
        "cells growth > 1.3": after[0]["growth above 1.3"],
        "cells growth > 2": after[0]["growth above 2"],
        "t import": t_import, "t block": t_block, "t tfi": t_tfi, "t smooth": t_smooth,
        "t quality": t_quality, "t export": t_export, "cgnscheck": "; ".join(said) or "silent",
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="build/bin")
    ap.add_argument("--shared", default="../shared")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--causes", action="store_true", help="where the spacing jumps come from")
    ap.add_argument("--floating", action="store_true",
                    help="smooth each model in one run with --bc shared=floating")
    args = ap.parse_args()
    args.cause_text = []
    args.bin = os.path.abspath(args.bin)
    args.shared = os.path.abspath(args.shared)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name, source, spacing in MODELS:
            try:
                rows.append(model_row(args, name, source, spacing, work))
            except RuntimeError as e:
                print(f"{name}: {e}", file=sys.stderr)
    if not rows:
        return 1
    keys = list(rows[0].keys())
    for k in keys:
        cells = []
        for r in rows:
            v = r[k]
            cells.append(f"{v:.3g}" if isinstance(v, float) else str(v))
        print(f"| {k} | " + " | ".join(cells) + " |")
    print(f"(load: {os.getloadavg()[0]:.2f})")
    for text in args.cause_text:
        print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
