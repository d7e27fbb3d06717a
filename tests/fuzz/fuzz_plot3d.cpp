// Fuzz io::read_plot3d (layout detection: ASCII, binary in either byte order, record markers,
// single/multi-block, precision, iblank) and plot3d_surface_grids. read_plot3d takes a path, so
// the input goes to a memfd read through /proc/self/fd/N. An accepted file's blocks have
// positive dimensions and node_count() coordinates each.
#include "fuzz_common.h"

#include "surfgrid/io/grid.h"
#include "surfgrid/io/plot3d.h"

#include <cstdint>
#include <sys/mman.h>
#include <unistd.h>

namespace {
int memory_file() {
  static int fd = memfd_create("fuzz.p3d", 0);
  return fd;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const int fd = memory_file();
  if (fd < 0) sg::fuzz::finding("memfd_create failed");
  if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != ssize_t(size))
    sg::fuzz::finding("memfd write failed");
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  sg::io::Plot3dFile file;
  try {
    file = sg::io::read_plot3d(path);
  } catch (const sg::Error& e) {
    sg::fuzz::check_refusal(e, path);
    return 0;
  }
  sg::fuzz::check(!file.blocks.empty(), "accepted a file with no block");
  for (const auto& b : file.blocks) {
    sg::fuzz::check(b.ni > 0 && b.nj > 0 && b.nk > 0, "accepted a block dimension <= 0");
    const size_t n = b.node_count();
    sg::fuzz::check(b.x.size() == n && b.y.size() == n && b.z.size() == n,
                    "block coordinates are not ni*nj*nk long");
    sg::fuzz::check(b.iblank.empty() || b.iblank.size() == n, "iblank of the wrong length");
  }
  try {
    const auto grids = sg::io::plot3d_surface_grids(file, path);
    for (const auto& g : grids)
      sg::fuzz::check(g.ni >= 2 && g.nj >= 2 && g.x.size() == g.node_count(),
                      "surface grid of the wrong size");
  } catch (const sg::Error& e) {
    sg::fuzz::check_refusal(e, path);
  }
  return 0;
}
