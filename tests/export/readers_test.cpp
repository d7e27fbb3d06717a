// Readers that no one here wrote read our exports: VTK's XML, Plot3D and CGNS readers (through
// check_readers.py and /usr/bin/python3 with python3-vtk9) must give back the coordinates and
// fields we wrote, 1e-12 relative in double precision, float precision in single.
#include "export_test_grids.h"
#include "surfgrid/io/export_cgns.h"
#include "surfgrid/io/export_plot3d.h"
#include "surfgrid/io/export_vtk.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace sg;
using namespace sg::io;
using nlohmann::json;

namespace {

// Two blocks of different sizes and scales, with two cell fields each.
struct Blocks {
  std::vector<Grid> grids = {test::wavy_grid(9, 6), test::wavy_grid(5, 11, 250.0, -40.0)};
  std::vector<ExportBlock> blocks;
  Blocks() {
    blocks = export_blocks(grids);
    blocks[0].name = "wing upper";
    blocks[1].name = "fuselage";
    for (ExportBlock& block : blocks) {
      const Grid& g = *block.grid;
      CellField a{"scaled_jacobian", {}}, b{"aspect_ratio", {}};
      for (int j = 0; j + 1 < g.nj; ++j)
        for (int i = 0; i + 1 < g.ni; ++i) {
          a.values.push_back(std::cos(0.37 * i + 0.11 * j));
          b.values.push_back(1.0 + std::exp(0.05 * i - 0.2 * j) / 3.0);
        }
      block.cell_fields = {a, b};
    }
  }
};

json block_json(const ExportBlock& block, bool with_fields) {
  const Grid& g = *block.grid;
  json out = {{"ni", g.ni}, {"nj", g.nj}, {"x", g.x}, {"y", g.y},
              {"z", g.z},   {"u", g.u},   {"v", g.v}};
  if (with_fields) {
    json cells = json::object();
    for (const CellField& field : block.cell_fields) cells[field.name] = field.values;
    out["cells"] = cells;
  }
  return out;
}

json case_json(const std::string& label, const std::string& reader, const std::string& file,
               Precision precision, const std::vector<ExportBlock>& blocks, bool with_fields) {
  json out = {{"label", label},
              {"reader", reader},
              {"file", file},
              {"precision", precision == Precision::double_precision ? "double" : "single"}};
  out["blocks"] = json::array();
  for (const ExportBlock& block : blocks) out["blocks"].push_back(block_json(block, with_fields));
  return out;
}

// Runs check_readers.py on the cases; prints its table (the reader matrix) and requires success.
void check_with_vtk(const test::TempDir& dir, const json& cases) {
  const std::string manifest = dir.file("manifest.json");
  std::ofstream(manifest) << cases.dump();
  const test::ToolRun run = test::run_command("/usr/bin/python3 " + std::string(SG_SOURCE_DIR) +
                                              "/tests/export/check_readers.py " + manifest);
  INFO(run.out << run.err);
  std::cout << run.out; // the reader matrix, in the test log
  REQUIRE(run.exit_code == 0);
}

std::string precision_name(Precision p) {
  return p == Precision::double_precision ? "double" : "single";
}

} // namespace

TEST_CASE("write_vts and write_vtm are read by VTK's XML readers", "[export][vtk]") {
  test::TempDir dir;
  const Blocks data;
  json cases = json::array();
  const std::pair<VtkEncoding, const char*> encodings[] = {
      {VtkEncoding::ascii, "ascii"}, {VtkEncoding::base64, "base64"}, {VtkEncoding::raw, "raw"}};
  for (const auto& [encoding, encoding_name] : encodings)
    for (Precision precision : {Precision::double_precision, Precision::single_precision})
      for (ByteOrder order : {ByteOrder::little_endian, ByteOrder::big_endian}) {
        if (encoding == VtkEncoding::ascii && order == ByteOrder::big_endian) continue;
        const VtkOptions options{encoding, precision, order};
        const std::string label = std::string(encoding_name) + " " + precision_name(precision) +
                                  (order == ByteOrder::big_endian ? " big-endian" : "");
        const std::string stem = dir.file(std::to_string(cases.size()));
        write_vts(data.blocks[1], stem + ".vts", options);
        cases.push_back(
            case_json("vts " + label, "vts", stem + ".vts", precision, {data.blocks[1]}, true));
        const std::vector<std::string> written = write_vtm(data.blocks, stem + ".vtm", options);
        REQUIRE(written == std::vector<std::string>{stem + "_0.vts", stem + "_1.vts"});
        cases.push_back(
            case_json("vtm " + label, "vtm", stem + ".vtm", precision, data.blocks, true));
      }
  // Negative control: the checker must see a change of one part in 1e9 in one coordinate.
  json perturbed = cases[1]; // vtm ascii double
  perturbed["label"] = "control: perturbed reference";
  perturbed["blocks"][1]["x"][7] = double(perturbed["blocks"][1]["x"][7]) * (1 + 1e-9);
  perturbed["expect_failure"] = true;
  cases.push_back(perturbed);
  check_with_vtk(dir, cases);
}

TEST_CASE("write_plot3d is read by vtkMultiBlockPLOT3DReader", "[export][plot3d]") {
  test::TempDir dir;
  const Blocks data;
  json cases = json::array();
  for (bool binary : {true, false})
    for (Precision precision : {Precision::double_precision, Precision::single_precision})
      for (ByteOrder order : {ByteOrder::little_endian, ByteOrder::big_endian})
        for (bool markers : {false, true})
          for (bool multi : {true, false}) {
            if (!binary && (order == ByteOrder::big_endian || markers)) continue;
            const bool iblank = multi && markers; // some of each, not every combination
            Plot3dLayout layout{
                binary ? Plot3dEncoding::binary : Plot3dEncoding::ascii, precision, order, markers,
                multi ? Plot3dBlocks::multiple : Plot3dBlocks::single,   iblank};
            std::vector<ExportBlock> blocks = data.blocks;
            if (!multi) blocks.resize(1);
            const std::string file = dir.file(std::to_string(cases.size()) + ".xyz");
            write_plot3d(blocks, file, layout);
            const std::string label =
                std::string(binary ? "binary " : "ascii ") + precision_name(precision) +
                (binary ? (order == ByteOrder::big_endian ? " big" : " little") : "") +
                (markers ? " markers" : "") + (multi ? " multi" : " single") +
                (iblank ? " iblank" : "");
            json c = case_json("plot3d " + label, "plot3d", file, precision, blocks, false);
            c["binary"] = binary;
            c["byte_order"] = order == ByteOrder::big_endian ? "big" : "little";
            c["markers"] = markers;
            c["multi"] = multi;
            c["iblank"] = iblank;
            cases.push_back(c);
            if (binary && markers && order == ByteOrder::big_endian) {
              json wrong = c; // negative control: the reader told the wrong byte order
              wrong["byte_order"] = "little";
              wrong["label"] = "control: read as little-endian";
              wrong["expect_failure"] = true;
              cases.push_back(wrong);
            }
            if (binary && multi) { // VTK's own detection must find our layout too
              c["auto_detect"] = true;
              c["label"] = "plot3d auto-detect " + label;
              cases.push_back(c);
            }
          }
  check_with_vtk(dir, cases);
}

// cgnscheck's messages: lines starting "ERROR" or "WARNING".
struct CgnsCheck {
  int errors = 0, warnings = 0, name_warnings = 0;
  std::string output;
};

CgnsCheck run_cgnscheck(const std::string& options, const std::string& file) {
  const test::ToolRun run = test::run_command("cgnscheck " + options + " " + file + " 2>&1");
  CgnsCheck result;
  result.output = run.out;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("ERROR", 0) == 0) ++result.errors;
    if (line.rfind("WARNING", 0) == 0) {
      ++result.warnings;
      if (line == "WARNING:not a CGNS data-name identifier") ++result.name_warnings;
    }
  }
  if (run.exit_code != 0) ++result.errors;
  return result;
}

TEST_CASE("write_cgns is read by vtkCGNSReader and passes cgnscheck", "[export][cgns]") {
  test::TempDir dir;
  Blocks data;
  data.grids[1].units = "m"; // a zone with its own DimensionalUnits
  json cases = json::array();
  for (CgnsFieldsNode node : {CgnsFieldsNode::flow_solution, CgnsFieldsNode::discrete_data})
    for (Precision precision : {Precision::double_precision, Precision::single_precision})
      for (bool fields : {false, true})
        for (int nblocks : {1, 2}) {
          std::vector<ExportBlock> blocks = data.blocks;
          blocks.resize(size_t(nblocks));
          size_t named_fields = 0;
          for (ExportBlock& block : blocks) {
            if (!fields) block.cell_fields.clear();
            named_fields += 2 + block.cell_fields.size();
          }
          const std::string file = dir.file(std::to_string(cases.size()) + ".cgns");
          const bool flow = node == CgnsFieldsNode::flow_solution;
          write_cgns(blocks, file, {precision, node});
          json c = case_json("cgns " + std::string(flow ? "" : "discrete ") +
                                 precision_name(precision) + (fields ? " cell fields" : "") + " " +
                                 std::to_string(nblocks) + " zone(s)",
                             "cgns", file, precision, blocks, true);
          c["fields"] = flow; // vtkCGNSReader does not load DiscreteData
          cases.push_back(c);

          const CgnsCheck check = run_cgnscheck("", file);
          INFO(check.output);
          CHECK(check.errors == 0);
          if (flow) {
            // SIDS has no data-name identifier for u, v or grid metrics: cgnscheck's level-3
            // (style) warning once per field, and nothing else; at level 2 it is silent.
            CHECK(check.warnings == int(named_fields));
            CHECK(check.name_warnings == int(named_fields));
            const CgnsCheck level2 = run_cgnscheck("-w 2", file);
            INFO(level2.output);
            CHECK(level2.errors == 0);
            CHECK(level2.warnings == 0);
          } else {
            CHECK(check.warnings == 0);
          }
        }
  check_with_vtk(dir, cases);
}

TEST_CASE("write_cgns with connectivity passes cgnscheck and loads every zone in VTK",
          "[export][cgns]") {
  test::TempDir dir;
  test::ConnectedBlocks connected;
  const std::string file = dir.file("connected.cgns");
  write_cgns(connected.blocks, file);
  const CgnsCheck level2 = run_cgnscheck("-w 2", file);
  INFO(level2.output);
  CHECK(level2.errors == 0);
  CHECK(level2.warnings == 0);
  json cases = json::array();
  json c = case_json("cgns connected 3 zones", "cgns", file, Precision::double_precision,
                     connected.blocks, false);
  c["fields"] = true;
  cases.push_back(c);
  check_with_vtk(dir, cases);
}
