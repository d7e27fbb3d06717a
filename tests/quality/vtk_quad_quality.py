#!/usr/bin/python3
"""Print vtkMeshQuality's quad metrics for every cell of a structured grid (cross-check of
libs/quality/verdict_quad.h, run by verdict_vtk_test.cpp).

Input (argv[1]): a VTK XML structured grid (.vts, e.g. written by sg-export), or a text dump:
first line "ni nj", then ni*nj lines "x y z", i fastest.
Output (stdout): one line per cell (VTK cell order: i fastest), the values of
jacobian scaled_jacobian skew aspect_ratio taper warpage stretch condition area, %.17g each.
"""
import sys

import vtk

METRICS = ["QuadJacobian", "QuadScaledJacobian", "QuadSkew", "QuadAspectRatio", "QuadTaper",
           "QuadWarpage", "QuadStretch", "QuadCondition", "QuadArea"]


def read_vts(path):
    reader = vtk.vtkXMLStructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfPoints() == 0:
        sys.exit("%s: no points read" % path)
    return grid


def read_dump(path):
    with open(path) as f:
        ni, nj = (int(w) for w in f.readline().split())
        points = vtk.vtkPoints()
        points.SetDataTypeToDouble()
        for _ in range(ni * nj):
            x, y, z = (float(w) for w in f.readline().split())
            points.InsertNextPoint(x, y, z)
    grid = vtk.vtkStructuredGrid()
    grid.SetDimensions(ni, nj, 1)
    grid.SetPoints(points)
    return grid


def main():
    path = sys.argv[1]
    grid = read_vts(path) if path.endswith(".vts") else read_dump(path)
    functions = [getattr(vtk.vtkMeshQuality, name) for name in METRICS]
    out = []
    for c in range(grid.GetNumberOfCells()):
        cell = grid.GetCell(c)
        if cell.GetCellType() != vtk.VTK_QUAD:
            sys.exit("cell %d is not a quad" % c)
        out.append(" ".join("%.17g" % fn(cell) for fn in functions))
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
