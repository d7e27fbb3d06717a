#!/usr/bin/python3
"""Read our exported files with VTK's readers and compare with what we wrote.

Usage: check_readers.py MANIFEST.json

The manifest (written by tests/export/readers_test.cpp) lists cases: a file, the reader to use
(vts, vtm, plot3d, cgns), the precision written, the reader options for Plot3D, and the blocks as
written (ni, nj, x, y, z, u, v and cell fields). Coordinates and fields must come back to 1e-12
relative in double precision and to float precision (2^-24 relative, rounded once) in single.
Any VTK error or warning fails the case. A case marked "expect_failure" (a negative control:
wrong reader options, or a perturbed reference) passes only if it fails. Prints one line per case
(the reader matrix) and exits non-zero if any case does not come out as expected.
"""
import json
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

TOLERANCE = {"double": 1e-12, "single": 2.0 ** -24 * 1.0001}


class Messages:
    """Collects VTK errors and warnings raised by a reader."""

    def __init__(self, algorithm):
        self.texts = []
        for event in ("ErrorEvent", "WarningEvent"):
            algorithm.AddObserver(event, self.record)

    def record(self, caller, event):
        self.texts.append(event)


def relative_error(read, written):
    """Max relative difference; a written null (a NaN or infinite value, which JSON cannot
    hold) must be read back as a non-finite value."""
    read = np.asarray(read, dtype=float).ravel()
    written = np.asarray([np.nan if w is None else w for w in written], dtype=float).ravel()
    if read.shape != written.shape:
        raise ValueError(f"{read.size} values read, {written.size} written")
    finite = np.isfinite(written)
    if np.any(np.isfinite(read[~finite])):
        raise ValueError("a non-finite value came back finite")
    read, written = read[finite], written[finite]
    scale = np.maximum(np.abs(written), np.finfo(float).tiny)
    return float(np.max(np.abs(read - written) / scale)) if read.size else 0.0


def structured_blocks(data_object):
    """The vtkStructuredGrid leaves of a (possibly nested) multiblock, in order."""
    if isinstance(data_object, vtk.vtkStructuredGrid):
        return [data_object]
    leaves = []
    if isinstance(data_object, vtk.vtkMultiBlockDataSet):
        for b in range(data_object.GetNumberOfBlocks()):
            child = data_object.GetBlock(b)
            if child is not None:
                leaves.extend(structured_blocks(child))
    return leaves


def compare_block(grid, block, check_fields):
    """Max relative errors (coordinates, fields) of one vtkStructuredGrid against a block."""
    dims = grid.GetDimensions()
    if tuple(dims) != (block["ni"], block["nj"], 1):
        raise ValueError(f"dimensions {tuple(dims)}, wrote {block['ni']}x{block['nj']}x1")
    points = vtk_to_numpy(grid.GetPoints().GetData())
    written = np.column_stack([block["x"], block["y"], block["z"]])
    coordinate_error = relative_error(points, written)
    field_error = 0.0
    if check_fields:
        for name in ("u", "v"):
            array = grid.GetPointData().GetArray(name)
            if array is None:
                raise ValueError(f"no point array '{name}'")
            field_error = max(field_error, relative_error(vtk_to_numpy(array), block[name]))
        for name, values in block.get("cells", {}).items():
            array = grid.GetCellData().GetArray(name)
            if array is None:
                raise ValueError(f"no cell array '{name}'")
            field_error = max(field_error, relative_error(vtk_to_numpy(array), values))
    return coordinate_error, field_error


def read_case(case):
    kind = case["reader"]
    if kind == "vts":
        reader = vtk.vtkXMLStructuredGridReader()
        reader.SetFileName(case["file"])
    elif kind == "vtm":
        reader = vtk.vtkXMLMultiBlockDataReader()
        reader.SetFileName(case["file"])
    elif kind == "plot3d":
        reader = vtk.vtkMultiBlockPLOT3DReader()
        reader.SetXYZFileName(case["file"])
        if case.get("auto_detect"):
            reader.AutoDetectFormatOn()
        else:
            reader.SetBinaryFile(int(case["binary"]))
            reader.SetMultiGrid(int(case["multi"]))
            reader.SetHasByteCount(int(case["markers"]))
            reader.SetIBlanking(int(case["iblank"]))
            reader.SetTwoDimensionalGeometry(0)
            reader.SetDoublePrecision(int(case["precision"] == "double"))
            if case["byte_order"] == "big":
                reader.SetByteOrderToBigEndian()
            else:
                reader.SetByteOrderToLittleEndian()
    elif kind == "cgns":
        reader = vtk.vtkCGNSReader()
        reader.SetFileName(case["file"])
    else:
        raise ValueError(f"unknown reader {kind}")
    messages = Messages(reader)
    if kind == "cgns":
        reader.UpdateInformation()
        reader.EnableAllPointArrays()
        reader.EnableAllCellArrays()
    reader.Update()
    output = reader.GetOutput() if kind != "plot3d" else reader.GetOutput()
    return reader, output, messages


def main():
    with open(sys.argv[1]) as f:
        cases = json.load(f)
    failures = 0
    print(f"{'case':44} {'reader':32} {'blocks':>6} {'coord err':>10} {'field err':>10}  result")
    for case in cases:
        names = {"vts": "vtkXMLStructuredGridReader", "vtm": "vtkXMLMultiBlockDataReader",
                 "plot3d": "vtkMultiBlockPLOT3DReader", "cgns": "vtkCGNSReader"}
        tolerance = TOLERANCE[case["precision"]]
        coordinate_error = field_error = float("nan")
        try:
            reader, output, messages = read_case(case)
            grids = structured_blocks(output)
            if len(grids) != len(case["blocks"]):
                raise ValueError(f"{len(grids)} blocks read, {len(case['blocks'])} written")
            coordinate_error = field_error = 0.0
            for grid, block in zip(grids, case["blocks"]):
                c, fe = compare_block(grid, block, case.get("fields", case["reader"] != "plot3d"))
                coordinate_error, field_error = max(coordinate_error, c), max(field_error, fe)
            if messages.texts:
                raise ValueError("VTK reported " + ", ".join(messages.texts))
            ok = coordinate_error <= tolerance and field_error <= tolerance
            result = "ok" if ok else f"FAIL (tolerance {tolerance:.3g})"
        except Exception as error:  # a failed read is a failed case, reported with the rest
            ok, result = False, f"FAIL: {error}"
        if case.get("expect_failure"):
            ok, result = not ok, ("failed as expected: " if not ok else "NOT DETECTED: ") + result
        failures += not ok
        print(f"{case['label']:44} {names[case['reader']]:32} {len(case['blocks']):6d} "
              f"{coordinate_error:10.3g} {field_error:10.3g}  {result}")
    print(f"{len(cases) - failures} of {len(cases)} cases ok")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
