#include "surfgrid/cad/occt_reference.h"

#include "read_cad_model.h"
#include "surfgrid/cad/detect_cad_format.h"
#include "surfgrid/core/error.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>

#include <algorithm>
#include <cmath>

#include <fstream>

namespace sg::cad {

struct OcctReference::Impl {
  CadModel model;
  BRepBuilderAPI_NurbsConvert nurbs;
  double size = 0;
};

OcctReference::OcctReference(const std::string& path, bool heal, bool sew) : impl_(new Impl) {
  impl_->model = read_cad_model(path, heal, sew);
  impl_->nurbs.Perform(impl_->model.shape, false);
  Bnd_Box box;
  BRepBndLib::Add(impl_->model.shape, box);
  impl_->size = box.IsVoid() ? 0.0 : std::sqrt(box.SquareExtent());
}

OcctReference::~OcctReference() = default;

int OcctReference::face_count() const {
  return impl_->model.faces.Extent();
}

double OcctReference::model_size() const {
  return impl_->size;
}

std::vector<Vec3>
OcctReference::converted_face_points(int id,
                                     const std::vector<std::pair<double, double>>& uv) const {
  const TopoDS_Face face = TopoDS::Face(impl_->nurbs.ModifiedShape(impl_->model.faces(id)));
  BRepAdaptor_Surface surface(face, false);
  std::vector<Vec3> points;
  for (const auto& [u, v] : uv) {
    const gp_Pnt p = surface.Value(u, v);
    points.push_back({p.X(), p.Y(), p.Z()});
  }
  return points;
}

std::vector<double>
OcctReference::distance_to_original_face_surface(int id, const std::vector<Vec3>& points) const {
  const TopoDS_Face face = TopoDS::Face(impl_->model.faces(id));
  Handle(ShapeAnalysis_Surface) analysis = new ShapeAnalysis_Surface(BRep_Tool::Surface(face));
  std::vector<double> distances;
  for (const Vec3& p : points) {
    analysis->ValueOfUV(gp_Pnt(p.x, p.y, p.z), 1e-12);
    distances.push_back(analysis->Gap());
  }
  return distances;
}

double OcctReference::own_edge_gap(int id) const {
  const TopoDS_Face face = TopoDS::Face(impl_->nurbs.ModifiedShape(impl_->model.faces(id)));
  const Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
  double gap = 0;
  for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge edge = TopoDS::Edge(ex.Current());
    double f0, l0, f1, l1;
    const Handle(Geom_Curve) c = BRep_Tool::Curve(edge, f0, l0);
    const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, face, f1, l1);
    if (c.IsNull() || pc.IsNull()) continue;
    for (int k = 0; k <= 8; ++k) {
      const double t = f0 + (l0 - f0) * k / 8.0;
      const gp_Pnt2d uv = pc->Value(t);
      gap = std::max(gap, surface->Value(uv.X(), uv.Y()).Distance(c->Value(t)));
    }
  }
  return gap;
}

std::array<double, 4> OcctReference::converted_surface_bounds(int id) const {
  const TopoDS_Face face = TopoDS::Face(impl_->nurbs.ModifiedShape(impl_->model.faces(id)));
  std::array<double, 4> b{};
  BRep_Tool::Surface(face)->Bounds(b[0], b[1], b[2], b[3]);
  return b;
}

int bare_transfer_face_count(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(&head[0], long(head.size()));
  head.resize(size_t(in.gcount()));
  return bare_occt_face_count(path, detect_cad_format(head) == DetectedFormat::iges);
}

} // namespace sg::cad
