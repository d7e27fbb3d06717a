#include "surfgrid/io/export_cgns.h"

#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/io/block_grids.h"

#include <cgnslib.h>

#include <array>
#include <set>

namespace sg::io {
namespace {

// Throws sg::Error(Output) with libcgns's message unless `status` is CG_OK.
void check(int status, const std::string& path, const std::string& what) {
  if (status != CG_OK)
    throw Error(ErrorKind::Output, path, "CGNS " + what, std::string(cg_get_error()));
}

// Closes the CGNS file if an exception leaves write_cgns before cg_close.
struct OpenFile {
  int fn = -1;
  ~OpenFile() {
    if (fn >= 0) cg_close(fn);
  }
};

bool cgns_length_unit(const std::string& units, CGNS_ENUMT(LengthUnits_t) & out) {
  if (units == "mm")
    out = CGNS_ENUMV(Millimeter);
  else if (units == "cm")
    out = CGNS_ENUMV(Centimeter);
  else if (units == "m")
    out = CGNS_ENUMV(Meter);
  else if (units == "in")
    out = CGNS_ENUMV(Inch);
  else if (units == "ft")
    out = CGNS_ENUMV(Foot);
  else
    return false;
  return true;
}

void write_units(CGNS_ENUMT(LengthUnits_t) length, const std::string& path) {
  check(cg_dataclass_write(CGNS_ENUMV(Dimensional)), path, "DataClass");
  check(cg_units_write(CGNS_ENUMV(MassUnitsNull), length, CGNS_ENUMV(TimeUnitsNull),
                       CGNS_ENUMV(TemperatureUnitsNull), CGNS_ENUMV(AngleUnitsNull)),
        path, "DimensionalUnits");
}

// CGNS node names: at most 32 characters, no '/', unique among the zones.
std::string zone_name(const std::string& wanted, size_t b, std::set<std::string>& used) {
  std::string name = wanted.empty() ? "block" + std::to_string(b + 1) : wanted;
  for (char& c : name)
    if (c == '/') c = '_';
  if (name.size() > 32) name.resize(32);
  for (int k = 2; !used.insert(name).second; ++k) {
    const std::string suffix = "_" + std::to_string(k);
    name = name.substr(0, 32 - suffix.size()) + suffix;
  }
  return name;
}

// Data in the file's precision: a float copy for single precision.
struct RealData {
  CGNS_ENUMT(DataType_t) type;
  std::vector<float> singles;
  const void* data;
  RealData(const std::vector<double>& values, Precision precision) {
    if (precision == Precision::double_precision) {
      type = CGNS_ENUMV(RealDouble);
      data = values.data();
    } else {
      type = CGNS_ENUMV(RealSingle);
      singles.assign(values.begin(), values.end());
      data = singles.data();
    }
  }
};

struct NamedValues {
  std::string name;
  const std::vector<double>* values;
};

// One FlowSolution_t or DiscreteData_t node (options.fields_node) at `location` holding the
// fields, with DataClass `data_class` on the node.
void write_fields(int fn, int base, int zone, const char* node, CGNS_ENUMT(GridLocation_t) location,
                  CGNS_ENUMT(DataClass_t) data_class, const std::vector<NamedValues>& fields,
                  const std::array<cgsize_t, 2>& size, const CgnsOptions& options,
                  const std::string& path, const std::string& where) {
  int n = 0;
  if (options.fields_node == CgnsFieldsNode::flow_solution) {
    check(cg_sol_write(fn, base, zone, node, location, &n), path, where + " " + node);
    for (const NamedValues& field : fields) {
      const RealData data(*field.values, options.precision);
      int f = 0;
      check(cg_field_write(fn, base, zone, n, data.type, field.name.c_str(), data.data, &f), path,
            where + " field " + field.name);
    }
    check(cg_goto(fn, base, "Zone_t", zone, "FlowSolution_t", n, "end"), path, where);
  } else {
    check(cg_discrete_write(fn, base, zone, node, &n), path, where + " " + node);
    check(cg_goto(fn, base, "Zone_t", zone, "DiscreteData_t", n, "end"), path, where);
    check(cg_gridlocation_write(location), path, where + " " + node);
    for (const NamedValues& field : fields) {
      const RealData data(*field.values, options.precision);
      // A structured zone's discrete data are 2D arrays of the location's size.
      check(cg_array_write(field.name.c_str(), data.type, 2, size.data(), data.data), path,
            where + " field " + field.name);
    }
  }
  check(cg_dataclass_write(data_class), path, where + " " + node);
}

// SIDS PointRange of a side range: 1-based (i, j) of its first node, then of its last.
std::array<cgsize_t, 4> point_range(const Grid& g, const SideRange& r) {
  const auto first = side_node(g, r.side, r.begin), last = side_node(g, r.side, r.end);
  return {first[0] + 1, first[1] + 1, last[0] + 1, last[1] + 1};
}

// The index axis a side runs along (0 = i, 1 = j), the one across it, and the sign of the
// step into the block across the side.
int along_axis(Side s) {
  return s == Side::imin || s == Side::imax ? 1 : 0;
}
int inward_sign(Side s) {
  return s == Side::imin || s == Side::jmin ? 1 : -1;
}

// SIDS Transform (a signed permutation, 1-based axes): where each index direction of the zone
// goes in the donor's. Along the interface: the donor's along axis, backwards if the donor range
// runs backwards. Across it: a step into this zone is a step out of the donor.
std::array<int, 2> transform(const ExportInterface& f) {
  const Side me = f.range.side, donor = f.donor_range.side;
  std::array<int, 2> t{};
  const int along_sign = f.donor_range.end > f.donor_range.begin ? 1 : -1;
  t[size_t(along_axis(me))] = along_sign * (along_axis(donor) + 1);
  const int across_sign = inward_sign(me) * -inward_sign(donor);
  t[size_t(1 - along_axis(me))] = across_sign * (1 - along_axis(donor) + 1);
  return t;
}

// The zone's ZoneGridConnectivity (GridConnectivity1to1_t) and ZoneBC (BC_t) nodes.
void write_connectivity(int fn, int base, int zone, const ExportBlock& block,
                        const std::vector<ExportBlock>& blocks,
                        const std::vector<std::string>& zone_names, const std::string& path,
                        const std::string& where) {
  std::set<std::string> used;
  for (const ExportInterface& f : block.interfaces) {
    const std::string name = zone_name(f.name, used.size(), used);
    auto range = point_range(*block.grid, f.range);
    auto donor_range = point_range(*blocks[f.donor].grid, f.donor_range);
    auto t = transform(f);
    int index = 0;
    check(cg_1to1_write(fn, base, zone, name.c_str(), zone_names[f.donor].c_str(), range.data(),
                        donor_range.data(), t.data(), &index),
          path, where + " interface " + name);
  }
  for (const ExportBoundary& b : block.boundaries) {
    const std::string name = zone_name(b.name, used.size(), used);
    auto range = point_range(*block.grid, b.range);
    int index = 0;
    check(cg_boco_write(fn, base, zone, name.c_str(), CGNS_ENUMV(BCTypeUserDefined),
                        CGNS_ENUMV(PointRange), 2, range.data(), &index),
          path, where + " boundary " + name);
  }
}

} // namespace

void write_cgns(const std::vector<ExportBlock>& blocks, const std::string& path,
                const CgnsOptions& options) {
  validate_export_blocks(blocks, path);
  std::vector<CGNS_ENUMT(LengthUnits_t)> units(blocks.size());
  for (size_t b = 0; b < blocks.size(); ++b)
    if (!cgns_length_unit(blocks[b].grid->units, units[b]))
      throw_bad_input(path, "block " + std::to_string(b + 1),
                      "units '" + blocks[b].grid->units +
                          "' have no CGNS LengthUnits (mm, cm, m, in, ft)");

  AtomicFile target(path, true, AtomicFile::Naming::named); // libcgns opens it by name
  OpenFile file;
  check(cg_open(target.temporary_path().c_str(), CG_MODE_WRITE, &file.fn), path, "open");
  const int fn = file.fn;
  int base = 0;
  check(cg_base_write(fn, "Base", 2, 3, &base), path, "base");
  check(cg_goto(fn, base, "end"), path, "goto base");
  write_units(units[0], path);

  std::set<std::string> used_names;
  std::vector<std::string> names;
  for (size_t b = 0; b < blocks.size(); ++b)
    names.push_back(zone_name(blocks[b].name, b, used_names));
  for (size_t b = 0; b < blocks.size(); ++b) {
    const ExportBlock& block = blocks[b];
    const Grid& g = *block.grid;
    const std::string& name = names[b];
    const std::string where = "zone " + name;
    cgsize_t size[6] = {g.ni, g.nj, g.ni - 1, g.nj - 1, 0, 0};
    int zone = 0;
    check(cg_zone_write(fn, base, name.c_str(), size, CGNS_ENUMV(Structured), &zone), path, where);
    check(cg_goto(fn, base, "Zone_t", zone, "end"), path, where);
    if (units[b] != units[0]) write_units(units[b], path);
    const std::string source = "patch id " + std::to_string(g.patch_id) + ", patch hash " +
                               (g.patch_hash.empty() ? std::string("none") : g.patch_hash) +
                               ", units " + g.units;
    check(cg_descriptor_write("SurfgridSource", source.c_str()), path, where);

    const std::pair<const char*, const std::vector<double>*> coordinates[] = {
        {"CoordinateX", &g.x}, {"CoordinateY", &g.y}, {"CoordinateZ", &g.z}};
    for (const auto& [coordinate, values] : coordinates) {
      const RealData data(*values, options.precision);
      int c = 0;
      check(cg_coord_write(fn, base, zone, data.type, coordinate, data.data, &c), path,
            where + " " + coordinate);
      // Exponents (mass, length, time, temperature, angle): a coordinate is a length. cgnscheck
      // warns "exponents not given" for a dimensional identifier without them.
      check(cg_goto(fn, base, "Zone_t", zone, "GridCoordinates_t", 1, "DataArray_t", c, "end"),
            path, where);
      const double length[5] = {0, 1, 0, 0, 0};
      check(cg_exponents_write(CGNS_ENUMV(RealDouble), length), path, where + " exponents");
    }

    std::vector<NamedValues> parameters = {{"u", &g.u}, {"v", &g.v}};
    write_fields(fn, base, zone, "ParametricCoordinates", CGNS_ENUMV(Vertex),
                 CGNS_ENUMV(NondimensionalParameter), parameters, {g.ni, g.nj}, options, path,
                 where);
    if (!block.cell_fields.empty()) {
      std::vector<NamedValues> cells;
      std::set<std::string> used_fields;
      for (const CellField& field : block.cell_fields)
        cells.push_back({zone_name(field.name, 0, used_fields), &field.values});
      write_fields(fn, base, zone, "CellFields", CGNS_ENUMV(CellCenter),
                   CGNS_ENUMV(NormalizedByUnknownDimensional), cells, {g.ni - 1, g.nj - 1}, options,
                   path, where);
    }
    write_connectivity(fn, base, zone, block, blocks, names, path, where);
  }
  const int closing = file.fn;
  file.fn = -1;
  check(cg_close(closing), path, "close");
  target.commit();
}

} // namespace sg::io
