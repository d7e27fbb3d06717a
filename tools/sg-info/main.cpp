// sg-info: print what patch files and grid files hold. The work is in file_info.h.
#include "file_info.h"
#include "loops_info.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/tool_main.h"
#include "surfgrid/io/patch.h"

#include <iostream>

int main(int argc, char** argv) {
  sg::ToolInfo info;
  info.name = "sg-info";
  info.usage = "sg-info [--json] FILE... | sg-info PATCHES.nurbs.json --loops --patch N";
  info.description =
      "Print what each patch file (.nurbs.json) or grid file (.sgrid) holds: per patch its id, "
      "name, degrees, pole counts, rationality, periodicity, domain and boundary loops; for a "
      "grid its size, patch, periodicity, units, coordinate ranges and side kinds. The kind of "
      "file is recognised by its content, not its name. Every file is read and checked "
      "completely; the first bad one stops with exit code 2.";
  info.epilog = "Examples:\n  sg-info model.nurbs.json\n  sg-info --json f3.ell.sgrid | jq .range";
  return sg::run_tool(
      info, argc, argv,
      [](sg::ToolOptions& tool) {
        tool.options.add_options()("json", "print the summary as JSON on stdout (an object for "
                                           "one file, an array of objects for several)")(
            "loops",
            "list the boundary loops of --patch N: per junction the index --corners "
            "takes, the edge use starting there, its edge id, 3D length and turning angle")(
            "patch", sg::po::value<int>(),
            "the patch for --loops")("file", sg::po::value<std::vector<std::string>>()->required(),
                                     "patch or grid files (positional)");
        tool.positional.add("file", -1);
      },
      [](const sg::po::variables_map& vm) {
        const auto files = vm["file"].as<std::vector<std::string>>();
        if (vm.count("loops")) {
          if (!vm.count("patch") || files.size() != 1)
            sg::throw_usage("--loops needs one patch file and --patch N");
          std::cout << sg::info::loops_text(sg::io::read_patch_file(files[0]),
                                            vm["patch"].as<int>(), files[0]);
          return 0;
        }
        nlohmann::ordered_json all = nlohmann::ordered_json::array();
        std::string text;
        for (const std::string& file : files) {
          all.push_back(sg::info::file_info(file));
          text += sg::info::file_info_text(all.back());
        }
        if (vm.count("json"))
          std::cout << (all.size() == 1 ? all[0] : all)
                           .dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace)
                    << "\n";
        else
          std::cout << text;
        return 0;
      });
}
