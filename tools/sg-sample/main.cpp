// sg-sample: write the project's own sample geometry (entry: sample/sample_geometry.h).
#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/sample/sample_geometry.h"
#ifdef SG_HAVE_CAD
#include "surfgrid/cad/export_step_iges.h"
#endif

#include <cstdio>
#include <iostream>

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void write_geometry(const std::string& name, const std::string& out) {
  const sg::io::PatchFile patches = sg::sample::make_sample(name);
  if (ends_with(out, ".nurbs.json")) return sg::io::write_patch_file(patches, out);
#ifdef SG_HAVE_CAD
  // A sample of several faces is one model: sewn, so that its faces share their edges.
  const bool sew = patches.patches.size() > 1;
  if (ends_with(out, ".step") || ends_with(out, ".stp"))
    return sg::cad::export_step_iges(patches, out, sg::cad::CadFormat::step, sew);
  if (ends_with(out, ".igs") || ends_with(out, ".iges"))
    return sg::cad::export_step_iges(patches, out, sg::cad::CadFormat::iges, sew);
#endif
  sg::throw_usage("-o " + out + ": the extension must be .step, .stp, .igs, .iges or .nurbs.json");
}

void write_cloud(const std::string& name, const std::string& out, int count, double noise,
                 uint64_t seed) {
  if (count < 1) sg::throw_usage("--count must be at least 1");
  if (!(noise >= 0)) sg::throw_usage("--noise must be >= 0");
  const auto points = sg::sample::sample_cloud(name, count, noise, seed);
  sg::write_file_atomically(
      out,
      [&](std::ostream& os) {
        char line[96];
        for (const sg::Vec3& p : points) {
          std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
          os << line;
        }
      },
      false);
}

} // namespace

int main(int argc, char** argv) {
  sg::ToolInfo info{
      "sg-sample",
      "sg-sample --list | sg-sample NAME -o FILE.step|.igs|.nurbs.json | "
      "sg-sample cloud NAME -o FILE.xyz",
      "Writes the project's own test geometry (the paper's four examples and a badly\n"
      "parametrized surface) as STEP, IGES or a patch file, or a point cloud sampled "
      "from one\nof them with Gaussian noise along the surface normal.",
      ""};
  return sg::run_tool(
      info, argc, argv,
      [](sg::ToolOptions& t) {
        t.options.add_options()("list", "list the samples and exit")(
            "output,o", sg::po::value<std::string>(), "output file")(
            "count", sg::po::value<int>()->default_value(5000),
            "cloud: number of points")("noise", sg::po::value<double>()->default_value(0.0),
                                       "cloud: standard deviation of the normal noise (mm)")(
            "seed", sg::po::value<uint64_t>()->default_value(1), "cloud: random seed")(
            "words", sg::po::value<std::vector<std::string>>(), "NAME, or cloud NAME");
        t.positional.add("words", -1);
      },
      [](const sg::po::variables_map& vm) {
        if (vm.count("list")) {
          for (const auto& s : sg::sample::sample_list())
            std::cout << s.name << "\t" << s.description << "\n";
          return 0;
        }
        std::vector<std::string> words;
        if (vm.count("words")) words = vm["words"].as<std::vector<std::string>>();
        if (!vm.count("output")) sg::throw_usage("-o FILE is required (see sg-sample --help)");
        const std::string out = vm["output"].as<std::string>();
        const bool cloud_options =
            !vm["count"].defaulted() || !vm["noise"].defaulted() || !vm["seed"].defaulted();
        if (words.size() == 1 && words[0] == "cloud")
          sg::throw_usage("cloud needs the name of the sample to sample: sg-sample cloud NAME -o "
                          "FILE.xyz (sg-sample --list shows the names)");
        if (words.size() == 1) {
          if (cloud_options)
            sg::throw_usage("--count, --noise and --seed are for point clouds: sg-sample cloud " +
                            words[0] + " -o FILE.xyz");
          write_geometry(words[0], out);
        } else if (words.size() == 2 && words[0] == "cloud") {
          write_cloud(words[1], out, vm["count"].as<int>(), vm["noise"].as<double>(),
                      vm["seed"].as<uint64_t>());
        } else {
          sg::throw_usage("expected NAME or cloud NAME (sg-sample --list shows the names)");
        }
        return 0;
      });
}
