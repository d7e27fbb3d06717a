// Small operations on OpenCASCADE shapes shared by the reader and the writer of CAD files.
#pragma once

#include <TopoDS_Shape.hxx>

namespace sg::cad {

/// The diagonal of the shape's bounding box (1 for an empty shape): the scale of tolerances.
double shape_size(const TopoDS_Shape& shape);

/// The shape with faces whose boundary edges coincide within `tolerance` sharing those edges
/// (BRepBuilderAPI_Sewing); `free_edges`, if given, gets the count of edges left unshared.
TopoDS_Shape sewn(const TopoDS_Shape& shape, double tolerance, int* free_edges = nullptr);

} // namespace sg::cad
