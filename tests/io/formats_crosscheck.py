"""An independent reader written from docs/formats.md alone (no surfgrid code), used by
formats_test.cpp to check that the documentation and the C++ readers/writers agree.

Usage: formats_crosscheck.py FILE...   prints one JSON object per file on stdout:
  grid file:  {"kind": "grid", "ni", "nj", "encoding", "values": [5*ni*nj floats, field by field]}
  patch file: {"kind": "patch", "hashes": [patch hash of each patch, in file order]}
"""
import hashlib
import json
import struct
import sys


def read_grid(path):
    with open(path, "rb") as f:
        header = json.loads(f.readline())
        data = f.read()
    assert header["format"] == "surfgrid-grid" and header["version"] == 1
    assert header["fields"] == ["u", "v", "x", "y", "z"]
    ni, nj = header["ni"], header["nj"]
    count = 5 * ni * nj
    if header["encoding"] == "binary-le":
        assert len(data) == 8 * count, "size"
        values = list(struct.unpack("<%dd" % count, data))
    else:
        lines = data.decode("ascii").split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        assert len(lines) == count, "line count"
        values = [float(s) for s in lines]
    return {"kind": "grid", "ni": ni, "nj": nj, "encoding": header["encoding"], "values": values}


def patch_hash(p):
    b = bytearray(b"surfgrid-patch-hash-1\n")

    def i64(n):
        b.extend(struct.pack("<q", n))

    def f64(d):
        b.extend(struct.pack("<d", d))

    def u8(t):
        b.append(1 if t else 0)

    def doubles(a):
        i64(len(a))
        for d in a:
            f64(d)

    def points(flat, dims):
        i64(len(flat) // dims)
        for d in flat:
            f64(d)

    s = p["surface"]
    for k in ("degree_u", "degree_v", "poles_u", "poles_v"):
        i64(s[k])
    u8(s["periodic_u"])
    u8(s["periodic_v"])
    doubles(s["knots_u"])
    doubles(s["knots_v"])
    points(s["poles"], 3)
    doubles(s.get("weights", []))
    for k in ("u_min", "u_max", "v_min", "v_max"):
        f64(p["domain"][k])
    loops = p.get("loops", [])
    i64(len(loops))
    for loop in loops:
        u8(loop["outer"])
        i64(len(loop["edges"]))
        for e in loop["edges"]:
            i64(e["edge"])
            f64(e["t_first"])
            f64(e["t_last"])
            u8(e["reversed"])
            u8(e["seam"])
            c = e["pcurve"]
            i64(c["degree"])
            u8(c["periodic"])
            doubles(c["knots"])
            points(c["poles"], 2)
            doubles(c.get("weights", []))
    return hashlib.sha256(bytes(b)).hexdigest()


def read_patch_file(path):
    with open(path, "r", encoding="utf-8") as f:
        root = json.load(f)
    assert root["format"] == "surfgrid-nurbs" and root["version"] == 1
    return {"kind": "patch", "hashes": [patch_hash(p) for p in root["patches"]]}


def main():
    for path in sys.argv[1:]:
        with open(path, "rb") as f:
            first = f.readline()
        is_grid = b'"surfgrid-grid"' in first
        print(json.dumps(read_grid(path) if is_grid else read_patch_file(path)))


if __name__ == "__main__":
    main()
