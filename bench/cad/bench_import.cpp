// bench_cad: import_step_iges + write_patch_file (what sg-import does) against a bare
// OpenCASCADE read + TransferRoots of the same file, side by side in one run, on the five
// largest multi-face files of ../shared/cad. Target: wall-time ratio within 1.25.
// Each file: one untimed warm-up of both (page cache, OCCT's one-time static initialisation),
// then REPEATS alternating rounds (OCCT, import); the table shows the median of each, wall time
// (steady_clock) and process CPU time (std::clock: both threads of the import count).
// Usage: bench_cad [REPEATS (default 5)] [SHARED_DIR]
#include "surfgrid/cad/import_step_iges.h"
#include "surfgrid/cad/occt_reference.h"
#include "surfgrid/io/patch.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

struct Times {
  double wall = 0, cpu = 0;
};

template <class F> Times timed(F fn) {
  const auto w0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  fn();
  Times t;
  t.cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  return t;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::string shared = argc > 2 ? argv[2] : SG_SHARED_DIR;
  const char* files[] = {"linkrods_occt.stp", "soapbox.stp", "bearing_occt.igs", "turbine.stp",
                         "hammer_occt.igs"};
  const std::string out = "/tmp/bench_cad_" + std::to_string(::getpid()) + ".nurbs.json";
  std::printf("median of %d rounds; wall = steady_clock, cpu = process CPU (all threads)\n\n",
              repeats);
  std::printf("| file | bytes | faces | OCCT wall s | import wall s | ratio wall | OCCT cpu s | "
              "import cpu s | ratio cpu |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  double sum_occt = 0, sum_import = 0;
  for (const char* name : files) {
    const std::string path = shared + "/cad/" + name;
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const size_t bytes = ss.str().size();

    int faces = 0;
    size_t patches = 0;
    auto occt = [&] { faces = sg::cad::bare_transfer_face_count(path); };
    auto import = [&] {
      const sg::cad::ImportResult r = sg::cad::import_step_iges(path);
      sg::io::write_patch_file(r.patches, out);
      patches = r.patches.patches.size();
    };
    occt(); // warm-up
    import();
    std::vector<double> ow, oc, iw, ic;
    for (int k = 0; k < repeats; ++k) {
      const Times a = timed(occt);
      const Times b = timed(import);
      ow.push_back(a.wall);
      oc.push_back(a.cpu);
      iw.push_back(b.wall);
      ic.push_back(b.cpu);
    }
    std::remove(out.c_str());
    const double mow = median(ow), miw = median(iw), moc = median(oc), mic = median(ic);
    sum_occt += mow;
    sum_import += miw;
    std::printf("| %s | %zu | %d | %.3f | %.3f | %.2f | %.3f | %.3f | %.2f |%s\n", name, bytes,
                faces, mow, miw, miw / mow, moc, mic, mic / moc,
                int(patches) == faces ? "" : " (face count differs)");
  }
  std::printf("| total | | | %.3f | %.3f | %.2f | | | |\n", sum_occt, sum_import,
              sum_import / sum_occt);
  return 0;
}
