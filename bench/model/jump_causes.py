#!/usr/bin/python3
"""Where the spacing jumps of a blocked model come from, from its blocks file and grid files.

  bench/model/jump_causes.py MODEL.blocks.json GRID_DIR [--suffix .tfi.sgrid] [--top 5]

Interface pairs (as sg-quality --blocks compares them): how many jump by more than 1.3, 2 and 10
(max(h, h_d) / min(h, h_d), h the first spacing into each grid), and how many of those above 2 sit
at a block corner. Vertices: the ratio of the largest to the smallest end spacing of the edges
(CAD edges and cuts) that meet there, and whether the coarse edge has cells enough (>= 3 in its
end piece) for a graded distribution to help or has 1-2 cells (only more cells would). Then the
worst vertices and the worst interface pairs. Run by hand (bench/model/README.md).
"""
import argparse, collections, json, math, os, sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import sgrid  # noqa: E402 (bench/sgrid.py)

INWARD = [(1, 0), (-1, 0), (0, 1), (0, -1)]


def first_spacing(g, side, k):
    i, j = g.side_node(side, k)
    di, dj = INWARD[side]
    return math.dist(g.point(i, j), g.point(i + di, j + dj))


def interface_pairs(blocks, grids):
    rows = []
    for f in blocks["interfaces"]:
        a, d = grids[f["block"]], grids[f["donor"]]
        sa, sd = sgrid.SIDES.index(f["side"]), sgrid.SIDES.index(f["donor_side"])
        step = 1 if f["donor_end"] >= f["donor_begin"] else -1
        na = a.nj if sa < 2 else a.ni
        nd = d.nj if sd < 2 else d.ni
        for k in range(f["end"] - f["begin"] + 1):
            ka, kd = f["begin"] + k, f["donor_begin"] + step * k
            h, hd = first_spacing(a, sa, ka), first_spacing(d, sd, kd)
            if min(h, hd) <= 0:
                continue
            corner = ka in (0, na - 1) or kd in (0, nd - 1)
            rows.append((max(h, hd) / min(h, hd), corner, f["block"], f["side"], ka, f["donor"],
                         kd, f["edge"], h, hd))
    return sorted(rows, reverse=True)


def edge_points(blocks, grids):
    pts = {}  # (edge id, node) -> point, from the block sides that hold the edge
    for b in blocks["blocks"]:
        g = grids[b["id"]]
        for s in b["sides"]:
            if s["kind"] != "edges":
                continue
            k = 0
            for seg in s["segments"]:
                step = 1 if seg["to"] >= seg["from"] else -1
                count = abs(seg["to"] - seg["from"])
                for m in range(count + 1):
                    pts[(seg["edge"], seg["from"] + step * m)] = g.point(
                        *g.side_node(s["side"], k + m))
                k += count
    return pts


def vertex_ratios(blocks, grids):
    pts = edge_points(blocks, grids)
    ends = collections.defaultdict(list)  # vertex -> (end spacing, edge, cells of its end piece, length)
    for e in blocks["edges"]:
        c, br, i = e["cells"], e["breaks"], e["id"]
        if (i, 0) not in pts or (i, c) not in pts:
            continue
        ends[e["vertices"][0]].append((math.dist(pts[(i, 0)], pts[(i, 1)]), i, br[1] - br[0],
                                       e["length"]))
        ends[e["vertices"][1]].append((math.dist(pts[(i, c - 1)], pts[(i, c)]), i,
                                       br[-1] - br[-2], e["length"]))
    out = []
    for v, spacings in ends.items():
        spacings = [s for s in spacings if s[0] > 0]
        if len(spacings) >= 2:
            lo, hi = min(spacings), max(spacings)
            out.append((hi[0] / lo[0], v, lo, hi))
    return sorted(out, reverse=True)


def causes(blocks_path, grid_dir, suffix=".tfi.sgrid", top=5, out=sys.stdout):
    blocks = json.load(open(blocks_path))
    grids = {b["id"]: sgrid.read_grid(os.path.join(grid_dir, b["name"] + suffix))
             for b in blocks["blocks"]}
    pairs = interface_pairs(blocks, grids)
    above = {t: [r for r in pairs if r[0] > t] for t in (1.3, 2, 10)}
    print(f"interface pairs {len(pairs)}: jump > 1.3 {len(above[1.3])}, > 2 {len(above[2])} "
          f"({sum(r[1] for r in above[2])} at block corners), > 10 {len(above[10])}", file=out)
    verts = vertex_ratios(blocks, grids)
    big = [v for v in verts if v[0] > 2]
    print(f"vertices {len(verts)}: end spacings differ by > 2 at {len(big)}, > 10 at "
          f"{sum(v[0] > 10 for v in verts)}; of those > 2, the coarse edge has >= 3 cells at "
          f"{sum(v[3][2] >= 3 for v in big)} (a graded distribution can help), 1-2 cells at "
          f"{sum(v[3][2] < 3 for v in big)} (only more cells can)", file=out)
    for r, v, lo, hi in verts[:top]:
        print(f"  vertex {v}: {r:.1f}, edge {lo[1]} ({lo[3]:.3g} long, {lo[2]} cells at the end, "
              f"spacing {lo[0]:.3g}) next to edge {hi[1]} ({hi[3]:.3g} long, {hi[2]} cells, "
              f"spacing {hi[0]:.3g})", file=out)
    for r in pairs[:top]:
        print(f"  pair {r[0]:.1f}: block {r[2]} {r[3]} node {r[4]} / block {r[5]} node {r[6]} "
              f"(edge {r[7]}): first spacings {r[8]:.3g} and {r[9]:.3g}"
              f"{' at a block corner' if r[1] else ''}", file=out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("blocks")
    ap.add_argument("grid_dir")
    ap.add_argument("--suffix", default=".tfi.sgrid")
    ap.add_argument("--top", type=int, default=5)
    a = ap.parse_args()
    causes(a.blocks, a.grid_dir, a.suffix, a.top)
    return 0


if __name__ == "__main__":
    sys.exit(main())
