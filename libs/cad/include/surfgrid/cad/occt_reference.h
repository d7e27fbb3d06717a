// occt_reference: OpenCASCADE's own view of a model, so that tests and benchmarks outside
// libs/cad can compare the import with it without including OpenCASCADE.
//
// OcctReference reads a model as import_step_iges does (same checks, healing and sewing as asked;
// then NurbsConvert of the whole model), keeps
// the shapes, and answers with OpenCASCADE's evaluators:
// - converted_face_points: BRepAdaptor_Surface of face `id` after NurbsConvert at given (u,v) —
//   the patch's surface must agree with it point by point (same parametrisation);
// - distance_to_original_face_surface: for each point, its distance to the ORIGINAL surface of
//   face `id` (before conversion: the analytic, revolution, offset... surface), by
//   ShapeAnalysis_Surface projection — the conversion must not move the geometry.
// All lengths in millimetres. Face ids 1..face_count() in TopExp order, as in import.
// bare_transfer_face_count: a plain STEPControl_Reader / IGESControl_Reader read, TransferRoots,
// face count (no checks, no repair): the reference face count and the benchmark baseline.
// Errors: as import_step_iges; bare_transfer_face_count returns -1 when OCCT cannot read it.
// Cost: one read and transfer on construction; one projection per point.
#pragma once

#include "surfgrid/core/vec3.h"

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sg::cad {

class OcctReference {
public:
  explicit OcctReference(const std::string& path, bool heal = false, bool sew = false);
  ~OcctReference();
  OcctReference(const OcctReference&) = delete;
  OcctReference& operator=(const OcctReference&) = delete;

  int face_count() const;
  double model_size() const; // diagonal of the model's bounding box, mm
  std::vector<Vec3> converted_face_points(int id,
                                          const std::vector<std::pair<double, double>>& uv) const;
  std::vector<double> distance_to_original_face_surface(int id,
                                                        const std::vector<Vec3>& points) const;

  /// The largest distance, over the converted face's edges sampled at 9 parameters, between
  /// surface(pcurve(t)) and curve(t) as OpenCASCADE evaluates them (real files carry edges
  /// outside their own tolerance; deflector_msbo.igs has a 1e-7 edge 2.6e-4 off), mm.
  double own_edge_gap(int id) const;
  /// The parametric bounds of the converted face's surface before any extension.
  std::array<double, 4> converted_surface_bounds(int id) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

int bare_transfer_face_count(const std::string& path);

} // namespace sg::cad
