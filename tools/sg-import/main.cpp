// sg-import: IGES/STEP faces to NURBS patches. All the work is in cad/import_step_iges.h
// (and cad/list_faces.h for --list); this file only parses flags and prints.
#include "surfgrid/cad/face_selection.h"
#include "surfgrid/cad/import_step_iges.h"
#include "surfgrid/cad/list_faces.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/io/patch.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace {

void print_warnings(const std::string& input, const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::cerr << "sg-import: " << input << ": warning: " << w << "\n";
}

void print_list(const sg::cad::FaceList& list, bool json, const std::string& unit) {
  if (json) {
    nlohmann::json faces = nlohmann::json::array();
    for (const auto& f : list.faces)
      faces.push_back({{"id", f.id},
                       {"surface_type", f.surface_type},
                       {"loops", f.loops},
                       {"edges", f.edges},
                       {"degenerate_edges", f.degenerate_edges},
                       {"seam_edges", f.seam_edges},
                       {"area", f.area},
                       {"reversed", f.reversed}});
    std::cout << nlohmann::json{{"units", unit},
                                {"model_face_count", list.model_face_count},
                                {"faces", faces}}
                     .dump(1)
              << "\n";
    return;
  }
  std::printf("%5s  %-10s %5s %5s %10s %5s %14s %s\n", "face", "surface", "loops", "edges",
              "degenerate", "seams", ("area/" + unit + "^2").c_str(), "orientation");
  for (const auto& f : list.faces)
    std::printf("%5d  %-10s %5d %5d %10d %5d %14.6g %s\n", f.id, f.surface_type.c_str(), f.loops,
                f.edges, f.degenerate_edges, f.seam_edges, f.area,
                f.reversed ? "reversed" : "forward");
  std::printf("%zu of %d faces\n", list.faces.size(), list.model_face_count);
}

} // namespace

int main(int argc, char** argv) {
  const sg::ToolInfo info{
      "sg-import", "sg-import MODEL.(igs|iges|stp|step) -o OUT.nurbs.json [options]",
      "Reads an IGES or STEP model (recognised by content) and writes every face as an exact "
      "NURBS patch with its boundary loops to a patch file. Patch ids are the model's face "
      "indices (1..F, OpenCASCADE TopExp order, stable). Faces sharing an edge share its id.",
      "Examples:\n  sg-import wing.igs -o wing.nurbs.json\n  sg-import part.step --list\n"
      "  sg-import part.step --faces 1,4-7 --unit m -o part.nurbs.json"};
  return sg::run_tool(
      info, argc, argv,
      [](sg::ToolOptions& t) {
        t.options.add_options()("input", sg::po::value<std::string>(), "the IGES or STEP model")(
            "output,o", sg::po::value<std::string>(), "the patch file to write (.nurbs.json)")(
            "faces", sg::po::value<std::string>(), "faces to keep, e.g. 1,4-7 (default: all)")(
            "unit", sg::po::value<std::string>()->default_value("mm"),
            "length unit of the output: mm, cm, m, in, ft, um")(
            "heal", "apply OpenCASCADE shape healing (ShapeFix_Shape) first")(
            "sew", "sew the faces (BRepBuilderAPI_Sewing at 1e-6 of the model size) so that "
                   "neighbouring IGES trimmed faces share edges")(
            "list", "print a table of the model's faces and write nothing")(
            "json", "with --list: the table as JSON; otherwise a JSON summary on stdout");
        t.positional.add("input", 1);
      },
      [](const sg::po::variables_map& vm) {
        if (!vm.count("input")) sg::throw_usage("no input model given");
        const std::string input = vm["input"].as<std::string>();
        sg::cad::ImportOptions options;
        options.unit = vm["unit"].as<std::string>();
        sg::cad::millimetres_per_unit(options.unit); // a usage error before any reading
        options.heal = vm.count("heal") > 0;
        options.sew = vm.count("sew") > 0;
        if (vm.count("faces"))
          options.faces = sg::cad::parse_face_selection(vm["faces"].as<std::string>());
        const bool json = vm.count("json") > 0;
        if (vm.count("list")) {
          if (vm.count("output")) sg::throw_usage("--list writes nothing; drop -o");
          const sg::cad::FaceList list = sg::cad::list_faces(input, options);
          print_warnings(input, list.warnings);
          print_list(list, json, options.unit);
          return 0;
        }
        if (!vm.count("output")) sg::throw_usage("no output file given (-o OUT.nurbs.json)");
        const std::string output = vm["output"].as<std::string>();
        const sg::cad::ImportResult result = sg::cad::import_step_iges(input, options);
        print_warnings(input, result.warnings);
        sg::io::write_patch_file(result.patches, output);
        if (json) {
          std::cout << nlohmann::json{{"output", output},
                                      {"units", result.patches.units},
                                      {"model_face_count", result.model_face_count},
                                      {"patches", result.patches.patches.size()},
                                      {"edges", result.patches.edges.size()},
                                      {"warnings", result.warnings}}
                           .dump(1)
                    << "\n";
        }
        return 0;
      });
}
