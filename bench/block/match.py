#!/usr/bin/python3
"""Fraction of matched boundary nodes between the grid files of one model (from their coordinates).

A boundary node of one grid that lies within TOL of a boundary node of another grid is "on an
interface"; it is matched when that other grid has a node with the same x, y, z bit for bit.
With --patches FILE, only grids that share a CAD edge id (their headers' side segments, looked up
in the patch file) count as neighbours: coincident edges the CAD model does not share (unsewn
faces, double walls) are then left out.
With --within EPS a node counts as matched when the neighbour has a node within EPS (the measure
for per-face grids, which are never bit-identical).
Usage: match.py [--patches FILE] [--within EPS] TOL GRID...   prints: interface_nodes matched fraction
"""
import json
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import sgrid  # noqa: E402 (bench/sgrid.py)


def edge_ids(path, patches):
    h = sgrid.read_header(path)
    p = patches[h["patch"]["id"]]
    return {p["loops"][s["loop"]]["edges"][s["use"]]["edge"] for side in h["sides"]
            for s in side["segments"]}


def boundary(path):
    g = sgrid.read_grid(path)
    ni, nj = g.ni, g.nj
    x, y, z = g.field("x"), g.field("y"), g.field("z")
    idx = set()
    for i in range(ni):
        idx.add(i)
        idx.add(i + ni * (nj - 1))
    for j in range(nj):
        idx.add(ni * j)
        idx.add(ni - 1 + ni * j)
    return [(x[k], y[k], z[k]) for k in sorted(idx)]


def main():
    args = sys.argv[1:]
    shares = None
    paths = args[1:]
    if args[0] == "--patches":
        patches = {p["id"]: p for p in json.load(open(args[1]))["patches"]}
        args = args[2:]
        paths = args[1:]
        ids = [edge_ids(p, patches) for p in paths]
        shares = lambda g, h: bool(ids[g] & ids[h])
    within = None
    if args[0] == "--within":
        within = float(args[1])
        args = args[2:]
        paths = args[1:]
    tol = float(args[0])
    grids = [set(boundary(p)) for p in paths]
    cells = defaultdict(list)  # spatial hash of (grid, point)
    key = lambda p: tuple(int(c // (4 * tol)) for c in p)
    for g, pts in enumerate(grids):
        for p in pts:
            cells[key(p)].append((g, p))
    near = matched = 0
    for g, pts in enumerate(grids):
        for p in pts:
            kx, ky, kz = key(p)
            others = {}
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        for h, q in cells.get((kx + dx, ky + dy, kz + dz), ()):
                            if h != g and (shares is None or shares(g, h)) and max(abs(a - b) for a, b in zip(p, q)) <= tol:
                                d = max(abs(a - b) for a, b in zip(p, q))
                                others[h] = min(others.get(h, d), d)
            if not others:
                continue
            near += 1
            if all((p in grids[h]) if within is None else others[h] <= within for h in others):
                matched += 1
    print(near, matched, "%.4f" % (matched / near if near else 1.0))


if __name__ == "__main__":
    main()
