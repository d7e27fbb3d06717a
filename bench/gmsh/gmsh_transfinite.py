#!/usr/bin/python3
"""Gmsh's transfinite surface grid of one CAD face, written as a surfgrid .sgrid file.

The side-by-side benchmark (bench/gmsh/compare.sh) runs this with Mesh.Smoothing 0 and 100 and
then measures Gmsh's grid and ours with one and the same code, sg-quality.

Usage: gmsh_transfinite.py MODEL.step|.igs --face N --size NIxNJ --smoothing K -o OUT.sgrid
Prints one line of JSON: {"seconds": wall time of Gmsh's meshing, "ni", "nj", "status"}.
Exit 2 (with the reason in "status") when Gmsh cannot make a transfinite quad grid of the face.
"""
import argparse
import json
import struct
import sys
import time

import gmsh


def other_neighbour(nodes, p, q):
    """The neighbour of p in the cyclic quad `nodes` that is not q."""
    k = nodes.index(p)
    before, after = nodes[(k - 1) % 4], nodes[(k + 1) % 4]
    return after if before == q else before


def structured_order(quads):
    """(i,j) of every node of a topologically structured quad mesh, by propagation from one quad.

    Seeding one quad at (0,0),(1,0),(1,1),(0,1) and crossing shared edges assigns every node: the
    neighbour across edge (p0,p1) continues the step from the far side of this quad to p0.
    Conflicting assignments mean the mesh is not structured, which is reported, not guessed."""
    edge_quads = {}
    for q, nodes in enumerate(quads):
        for k in range(4):
            edge_quads.setdefault(frozenset((nodes[k], nodes[(k + 1) % 4])), []).append(q)
    index = dict(zip(quads[0], [(0, 0), (1, 0), (1, 1), (0, 1)]))
    done, stack = {0}, [0]
    while stack:
        q = stack.pop()
        nodes = quads[q]
        for k in range(4):
            p0, p1 = nodes[k], nodes[(k + 1) % 4]
            back = index[other_neighbour(nodes, p0, p1)]
            step = (index[p0][0] - back[0], index[p0][1] - back[1])
            for r in edge_quads[frozenset((p0, p1))]:
                if r in done:
                    continue
                for p, q_ in ((p0, p1), (p1, p0)):
                    node = other_neighbour(quads[r], p, q_)
                    want = (index[p][0] + step[0], index[p][1] + step[1])
                    if index.setdefault(node, want) != want:
                        raise ValueError("the quad mesh is not structured")
                done.add(r)
                stack.append(r)
    imin = min(i for i, _ in index.values())
    jmin = min(j for _, j in index.values())
    return {n: (i - imin, j - jmin) for n, (i, j) in index.items()}


def write_sgrid(path, ni, nj, u, v, x, y, z, units):
    header = {"format": "surfgrid-grid", "version": 1, "ni": ni, "nj": nj,
              "patch": {"id": 0, "hash": ""}, "periodic_i": False, "periodic_j": False,
              "units": units, "fields": ["u", "v", "x", "y", "z"], "encoding": "binary-le",
              "sides": [{"kind": "polyline", "segments": []} for _ in range(4)]}
    with open(path, "wb") as f:
        f.write((json.dumps(header) + "\n").encode())
        for field in (u, v, x, y, z):
            f.write(struct.pack("<%dd" % len(field), *field))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("--face", type=int, required=True)
    ap.add_argument("--size", required=True)
    ap.add_argument("--smoothing", type=int, default=0)
    ap.add_argument("-o", "--output", required=True)
    args = ap.parse_args()
    ni, nj = (int(t) for t in args.size.lower().split("x"))

    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.occ.importShapes(args.model)
    gmsh.model.occ.synchronize()
    faces = [t for _, t in gmsh.model.getEntities(2)]
    if args.face < 1 or args.face > len(faces):
        print(json.dumps({"status": "no face %d (the model has %d)" % (args.face, len(faces))}))
        return 2
    face = faces[args.face - 1]
    curves = [abs(t) for _, t in gmsh.model.getBoundary([(2, face)], oriented=True)]
    if len(curves) != 4:
        print(json.dumps({"status": "face has %d boundary curves, transfinite needs 4 (or "
                          "explicit corners)" % len(curves), "curves": len(curves)}))
        return 2
    # Opposite sides share no corner: the side opposite the first gets NI nodes too, the others NJ.
    # (getBoundary does not return the curves in loop order, so pairing by position is wrong.)
    ends = {c: {abs(t) for _, t in gmsh.model.getBoundary([(1, c)], oriented=False)} for c in curves}
    for c in curves:
        shares = bool(ends[c] & ends[curves[0]])
        gmsh.model.mesh.setTransfiniteCurve(c, ni if c == curves[0] or not shares else nj)
    # Mesh this face only (and its curves): the others are not part of the comparison.
    others = [(2, t) for t in faces if t != face]
    gmsh.model.occ.remove(gmsh.model.getEntities(3))
    gmsh.model.occ.remove(others, recursive=True)
    gmsh.model.occ.synchronize()
    gmsh.model.mesh.setTransfiniteSurface(face)
    gmsh.model.mesh.setRecombine(2, face)
    gmsh.option.setNumber("Mesh.Smoothing", args.smoothing)
    start = time.perf_counter()
    gmsh.model.mesh.generate(1)
    gmsh.model.mesh.generate(2)
    seconds = time.perf_counter() - start
    node_tags, coords, _ = gmsh.model.mesh.getNodes(2, face, includeBoundary=True)
    types, _, elem_nodes = gmsh.model.mesh.getElements(2, face)
    quads = []
    for t, nodes in zip(types, elem_nodes):
        if t != 3:
            print(json.dumps({"status": "Gmsh made non-quad elements (type %d)" % t}))
            return 2
        quads = [list(nodes[4 * k:4 * k + 4]) for k in range(len(nodes) // 4)]
    xyz = {int(n): coords[3 * k:3 * k + 3] for k, n in enumerate(node_tags)}
    ij = structured_order([[int(n) for n in q] for q in quads])
    gi = max(i for i, _ in ij.values()) + 1
    gj = max(j for _, j in ij.values()) + 1
    if gi * gj != len(ij):
        print(json.dumps({"status": "not a full %dx%d block" % (gi, gj)}))
        return 2
    if (gi, gj) == (nj, ni) and ni != nj:  # the seed quad's orientation decides; match the request
        ij = {node: (j, i) for node, (i, j) in ij.items()}
        gi, gj = gj, gi
    n = gi * gj
    x, y, z = [0.0] * n, [0.0] * n, [0.0] * n
    for node, (i, j) in ij.items():
        k = i + gi * j
        x[k], y[k], z[k] = xyz[node]
    uv = gmsh.model.getParametrization(2, face, [c for k in range(n) for c in (x[k], y[k], z[k])])
    u, v = list(uv[0::2]), list(uv[1::2])
    write_sgrid(args.output, gi, gj, u, v, x, y, z, "mm")
    gmsh.finalize()
    print(json.dumps({"status": "ok", "seconds": seconds, "ni": gi, "nj": gj}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
