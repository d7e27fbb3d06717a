#!/usr/bin/python3
"""Every interface of a blocks file, checked from the grid files' coordinates: node begin + k of
the block's side against node donor_begin +/- k of the donor's side, bit for bit.
Usage: interfaces.py MODEL.blocks.json GRID_DIR   prints: interface_nodes matched fraction
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import sgrid  # noqa: E402 (bench/sgrid.py)


def node(grid, side, k):
    return grid.point(*grid.side_node(side, k))


def main():
    blocks = json.load(open(sys.argv[1]))
    names = {b["id"]: b["name"] for b in blocks["blocks"]}
    grids = {}
    get = lambda b: grids.setdefault(b, sgrid.read_grid("%s/%s.tfi.sgrid" % (sys.argv[2], names[b])))
    total = matched = 0
    for f in blocks["interfaces"]:
        step = -1 if f["orientation"] == "reversed" else 1
        for k in range(f["end"] - f["begin"] + 1):
            total += 1
            matched += node(get(f["block"]), f["side"], f["begin"] + k) == \
                node(get(f["donor"]), f["donor_side"], f["donor_begin"] + step * k)
    print(total, matched, "%.4f" % (matched / total if total else 1.0))


if __name__ == "__main__":
    main()
