"""The .sgrid grid file (docs/formats.md "Grid file") for the bench scripts, read in one place:
a JSON header line, then the fields (u, v, x, y, z; ni*nj values each, i fastest) as binary-le
doubles or as text. Import it with bench/ on sys.path.
"""
import json
import struct

SIDES = ("imin", "imax", "jmin", "jmax")


class Grid:
    def __init__(self, header, values):
        self.header, self.values = header, values
        self.ni, self.nj = header["ni"], header["nj"]

    def field(self, name):
        """The ni*nj values of one field ("u", "v", "x", "y" or "z")."""
        n = self.ni * self.nj
        f = self.header["fields"].index(name)
        return self.values[f * n:(f + 1) * n]

    def point(self, i, j):
        n, q = self.ni * self.nj, i + self.ni * j
        f = self.header["fields"].index("x")
        return tuple(self.values[(f + c) * n + q] for c in range(3))

    def side_node(self, side, k):
        """(i, j) of node k along a side (an index into SIDES or its name), in increasing index."""
        s = SIDES.index(side) if isinstance(side, str) else side
        return [(0, k), (self.ni - 1, k), (k, 0), (k, self.nj - 1)][s]


def read_header(path):
    with open(path, "rb") as f:
        return json.loads(f.readline())


def read_grid(path):
    with open(path, "rb") as f:
        header = json.loads(f.readline())
        data = f.read()
    count = len(header["fields"]) * header["ni"] * header["nj"]
    if header["encoding"] == "binary-le":
        if len(data) != 8 * count:
            raise SystemExit("%s: %d bytes of values, expected %d" % (path, len(data), 8 * count))
        values = struct.unpack("<%dd" % count, data)
    else:
        values = [float(s) for s in data.split()]
        if len(values) != count:
            raise SystemExit("%s: %d values, expected %d" % (path, len(values), count))
    return Grid(header, values)
