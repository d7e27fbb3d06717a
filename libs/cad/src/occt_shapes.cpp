#include "occt_shapes.h"

#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <Bnd_Box.hxx>

#include <cmath>

namespace sg::cad {

double shape_size(const TopoDS_Shape& shape) {
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  return box.IsVoid() ? 1.0 : std::sqrt(box.SquareExtent());
}

TopoDS_Shape sewn(const TopoDS_Shape& shape, double tolerance, int* free_edges) {
  BRepBuilderAPI_Sewing sewing(tolerance);
  sewing.Add(shape);
  sewing.Perform();
  if (free_edges) *free_edges = sewing.NbFreeEdges();
  return sewing.SewedShape().IsNull() ? shape : sewing.SewedShape();
}

} // namespace sg::cad
