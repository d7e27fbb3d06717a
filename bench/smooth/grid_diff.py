#!/usr/bin/python3
"""How far two grids of the same face are apart: the largest node displacement |x_a - x_b|
relative to the local cell size (the shortest edge at the node in grid a), its mean, and the
largest parameter change |(u,v)_a - (u,v)_b|. For checking a change that is meant to move the
nodes by rounding only (docs/method.md: the default tolerance keeps them within 1e-6 cells of the
converged grid).

Usage: bench/smooth/grid_diff.py A.sgrid B.sgrid   (docs/formats.md)
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import sgrid  # noqa: E402 (bench/sgrid.py)


def read(path):
    """u, v, x, y, z as an array (5, nj, ni)."""
    g = sgrid.read_grid(path)
    return np.array([g.field(f) for f in ("u", "v", "x", "y", "z")]).reshape(5, g.nj, g.ni)


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 1
    a, b = read(sys.argv[1]), read(sys.argv[2])
    if a.shape != b.shape:
        print("grids differ in size: %s and %s" % (a.shape[1:], b.shape[1:]), file=sys.stderr)
        return 2
    pa, pb = a[2:5], b[2:5]
    # The shortest of the (up to 4) edges at each node of grid a.
    big = np.full(pa.shape[1:], np.inf)
    h = big.copy()
    di = np.sqrt(((pa[:, :, 1:] - pa[:, :, :-1]) ** 2).sum(axis=0))
    dj = np.sqrt(((pa[:, 1:, :] - pa[:, :-1, :]) ** 2).sum(axis=0))
    h[:, 1:] = np.minimum(h[:, 1:], di)
    h[:, :-1] = np.minimum(h[:, :-1], di)
    h[1:, :] = np.minimum(h[1:, :], dj)
    h[:-1, :] = np.minimum(h[:-1, :], dj)
    d = np.sqrt(((pa - pb) ** 2).sum(axis=0))
    rel = d / np.where(h > 0, h, np.inf)
    duv = np.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2)
    print("max displacement / cell %.3e, mean %.3e, max |d(u,v)| %.3e, identical nodes %d of %d" % (
        rel.max(), rel.mean(), duv.max(), int((duv == 0).sum()),
        d.size))
    return 0


if __name__ == "__main__":
    sys.exit(main())
