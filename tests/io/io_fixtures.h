// Fixtures shared by the io tests: a small trimmed patch file and a grid with awkward doubles.
#pragma once

#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "test_support.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace sg::test {

/// Doubles that stress a decimal round trip: 0.1-style values, 1/3, subnormals, -0.0, extremes,
/// and random bit patterns (finite only), `count` values in all.
std::vector<double> awkward_doubles(size_t count, std::uint64_t seed);

/// Two patches and five edges: patch 1 a rational bicubic 5x4 (random poles) with an outer loop of
/// four edge uses (one degenerate edge, one seam pair), patch 2 untrimmed, bilinear.
io::PatchFile sample_patch_file(std::uint64_t seed = 1);

/// ni x nj grid with awkward doubles in every field, patch 1, sides of every kind.
io::Grid sample_grid(int ni, int nj, std::uint64_t seed = 2);

bool same_bits(double a, double b);
bool same_bits(const std::vector<double>& a, const std::vector<double>& b);

} // namespace sg::test
