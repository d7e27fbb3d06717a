// The project's own test geometry: named samples that follow the paper's four examples
// (Khamayseh & Mastin 1996, Figs. 2-5) plus the badly parametrized surface that motivates the
// method, and point clouds sampled from them.
//
// sample_list(): names and one-line descriptions, in a fixed order.
// make_sample(name): the sample as a PatchFile in millimetres (patches without boundary loops:
// each face is its surface's whole parametric domain; sg-sample writes them to STEP through
// libs/cad and sg-import reads them back with their edges).
// sample_cloud(name, count, noise, seed): `count` points on the sample's first patch at
// pseudo-random (u,v) (a fixed generator, so the same seed gives the same points on every
// machine), each moved along the surface normal by Gaussian noise of standard deviation `noise`
// (mm).
// Errors: an unknown name throws sg::Error(Usage) listing the known ones.
#pragma once

#include "surfgrid/core/vec3.h"
#include "surfgrid/io/patch.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sg::sample {

struct SampleInfo {
  std::string name;
  std::string description;
};

std::vector<SampleInfo> sample_list();
io::PatchFile make_sample(const std::string& name);
std::vector<Vec3> sample_cloud(const std::string& name, int count, double noise, uint64_t seed);

} // namespace sg::sample
