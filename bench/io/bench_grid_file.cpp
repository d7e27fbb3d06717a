// bench_io: seconds to write and read a 1000 x 1000-node grid file (docs/formats.md "Grid file"),
// binary-le and text, through write_grid / read_grid (so including AtomicFile's fsync and rename
// and the reader's finiteness check). Target (issue 2): < 1 s each for binary.
// Usage: bench_io [NI NJ [REPEATS [DIR]]]   (default 1000 1000 3 /tmp)
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace {

// Node values like a real grid: a doubly curved patch, parameters in [0,1], coordinates in mm.
sg::io::Grid make_grid(int ni, int nj) {
  sg::io::Grid g;
  g.resize(ni, nj);
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int k = g.index(i, j);
      const double u = double(i) / (ni - 1), v = double(j) / (nj - 1);
      g.u[k] = u;
      g.v[k] = v;
      g.x[k] = 250.0 * std::cos(3.0 * u) + 10.0 * v;
      g.y[k] = 250.0 * std::sin(3.0 * u);
      g.z[k] = 400.0 * v + 5.0 * std::sin(7.0 * u * v);
    }
  g.patch_id = 1;
  g.patch_hash = std::string(64, '0');
  return g;
}

template <class F> double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int main(int argc, char** argv) {
  const int ni = argc > 2 ? std::atoi(argv[1]) : 1000;
  const int nj = argc > 2 ? std::atoi(argv[2]) : 1000;
  const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  const std::string dir = argc > 4 ? argv[4] : "/tmp";
  const sg::io::Grid grid = make_grid(ni, nj);
  const std::string path = dir + "/bench_io." + std::to_string(::getpid()) + ".sgrid";

  std::printf("grid file %d x %d = %zu nodes, 5 fields, best and median of %d runs\n", ni, nj,
              grid.node_count(), repeats);
  std::printf("%-10s %12s %12s %12s %12s %12s %8s\n", "encoding", "size MB", "write best",
              "write med", "read best", "read med", "target");
  for (auto encoding : {sg::io::GridEncoding::binary, sg::io::GridEncoding::text}) {
    std::vector<double> write_s, read_s;
    size_t bytes = 0;
    bool identical = true;
    for (int r = 0; r < repeats; ++r) {
      write_s.push_back(seconds([&] { sg::io::write_grid(grid, path, encoding); }));
      bytes = std::filesystem::file_size(path);
      sg::io::Grid back;
      read_s.push_back(seconds([&] { back = sg::io::read_grid(path); }));
      identical = identical && back.x == grid.x && back.u == grid.u && back.z == grid.z;
    }
    std::sort(write_s.begin(), write_s.end());
    std::sort(read_s.begin(), read_s.end());
    const bool binary = encoding == sg::io::GridEncoding::binary;
    const bool met =
        !binary || (write_s[write_s.size() / 2] < 1.0 && read_s[read_s.size() / 2] < 1.0);
    std::printf("%-10s %12.1f %11.3fs %11.3fs %11.3fs %11.3fs %8s%s\n",
                binary ? "binary-le" : "text", bytes / 1e6, write_s.front(),
                write_s[write_s.size() / 2], read_s.front(), read_s[read_s.size() / 2],
                binary ? (met ? "< 1 s ok" : "MISSED") : "-",
                identical ? "" : "  (READ BACK DIFFERS)");
  }
  std::filesystem::remove(path);

  // Patch file: one bicubic patch of 300 x 300 poles, i.e. 270000 pole coordinates as JSON.
  sg::io::PatchFile patches;
  sg::io::Patch p;
  p.id = 1;
  p.surface.degree_u = p.surface.degree_v = 3;
  p.surface.poles_u = p.surface.poles_v = 300;
  for (auto* knots : {&p.surface.knots_u, &p.surface.knots_v})
    for (int k = 0; k < 304; ++k) knots->push_back(std::clamp(k - 3, 0, 297) / 297.0);
  for (int j = 0; j < 300; ++j)
    for (int i = 0; i < 300; ++i)
      p.surface.poles.push_back({i * 0.37 + std::sin(j * 0.1), j * 0.41, std::cos(i * 0.05) * 7.3});
  p.u_max = p.v_max = 1;
  patches.patches.push_back(p);
  const std::string patch_path = dir + "/bench_io." + std::to_string(::getpid()) + ".nurbs.json";
  std::vector<double> write_s, read_s;
  for (int r = 0; r < repeats; ++r) {
    write_s.push_back(seconds([&] { sg::io::write_patch_file(patches, patch_path); }));
    read_s.push_back(seconds([&] { sg::io::read_patch_file(patch_path); }));
  }
  std::sort(write_s.begin(), write_s.end());
  std::sort(read_s.begin(), read_s.end());
  std::printf("\npatch file, one 300 x 300-pole bicubic (270000 numbers), %.1f MB\n",
              std::filesystem::file_size(patch_path) / 1e6);
  std::printf("%-10s %12s %12s %12s %12s\n", "", "write best", "write med", "read best",
              "read med");
  std::printf("%-10s %11.3fs %11.3fs %11.3fs %11.3fs   (%.2f / %.2f us per number)\n", "json",
              write_s.front(), write_s[write_s.size() / 2], read_s.front(),
              read_s[read_s.size() / 2], write_s.front() / 270000 * 1e6,
              read_s.front() / 270000 * 1e6);
  std::filesystem::remove(patch_path);
  return 0;
}
