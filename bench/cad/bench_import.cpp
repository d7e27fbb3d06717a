// bench_cad: time of import_step_iges + write_patch_file (what sg-import does) against a bare
// OpenCASCADE read + TransferRoots of the same file, one run each, on the five largest
// multi-face files of ../shared/cad. Target: ratio within 1.25.
// Usage: bench_cad [SHARED_DIR]
#include "surfgrid/cad/import_step_iges.h"
#include "surfgrid/cad/occt_reference.h"
#include "surfgrid/io/patch.h"

#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {
// Process CPU seconds: the machine this runs on is often shared, and wall time then measures
// the neighbours; both runs are single-threaded here.
double cpu_seconds() {
  return double(std::clock()) / CLOCKS_PER_SEC;
}
} // namespace

int main(int argc, char** argv) {
  const std::string shared = argc > 1 ? argv[1] : SG_SHARED_DIR;
  const char* files[] = {"linkrods_occt.stp", "soapbox.stp", "bearing_occt.igs", "turbine.stp",
                         "hammer_occt.igs"};
  const std::string out = "/tmp/bench_cad_" + std::to_string(::getpid()) + ".nurbs.json";
  std::printf("%-20s %8s %6s %12s %12s %7s\n", "file", "bytes", "faces", "occt/cpu s",
              "import/cpu s", "ratio");
  double total_occt = 0, total_import = 0;
  for (const char* name : files) {
    const std::string path = shared + "/cad/" + name;
    std::ifstream in(path, std::ios::binary); // warm the page cache for both runs
    std::stringstream ss;
    ss << in.rdbuf();
    const size_t bytes = ss.str().size();

    double t0 = cpu_seconds();
    const int faces = sg::cad::bare_transfer_face_count(path);
    const double occt = cpu_seconds() - t0;

    t0 = cpu_seconds();
    const sg::cad::ImportResult r = sg::cad::import_step_iges(path);
    sg::io::write_patch_file(r.patches, out);
    const double import = cpu_seconds() - t0;
    std::remove(out.c_str());

    total_occt += occt;
    total_import += import;
    std::printf("%-20s %8zu %6d %12.3f %12.3f %7.2f%s\n", name, bytes, faces, occt, import,
                import / occt,
                int(r.patches.patches.size()) == faces ? "" : "  (face count differs)");
  }
  std::printf("%-20s %8s %6s %12.3f %12.3f %7.2f\n", "total", "", "", total_occt, total_import,
              total_import / total_occt);
  return 0;
}
