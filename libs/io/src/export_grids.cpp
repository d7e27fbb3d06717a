#include "surfgrid/io/export_grids.h"

#include "surfgrid/core/error.h"
#include "surfgrid/io/export_plot3d.h"
#include "surfgrid/io/export_vtk.h"

namespace sg::io {

ExportFormat parse_export_format(const std::string& name) {
  if (name == "plot3d") return ExportFormat::plot3d;
  if (name == "vts") return ExportFormat::vts;
  if (name == "vtm") return ExportFormat::vtm;
  if (name == "cgns") return ExportFormat::cgns;
  throw_usage("--format: unknown format '" + name + "' (plot3d, vts, vtm, cgns)");
}

void check_export_options(const ExportOptions& options, size_t block_count, bool has_cell_fields) {
  const bool plot3d = options.format == ExportFormat::plot3d;
  const bool vtk = options.format == ExportFormat::vts || options.format == ExportFormat::vtm;
  const bool cgns = options.format == ExportFormat::cgns;
  if (block_count == 0) throw_usage("no input grid");
  if (options.format == ExportFormat::vts && block_count > 1)
    throw_usage("a .vts file holds one block, got " + std::to_string(block_count) +
                " grids: use --format vtm");
  if (cgns && options.ascii) throw_usage("--ascii: CGNS files are binary (HDF5)");
  if (options.byte_order && (options.ascii || cgns))
    throw_usage(std::string("--byte-order applies to binary Plot3D and VTK only") +
                (cgns ? " (CGNS/HDF5 records its own)" : ""));
  if (options.record_markers && (!plot3d || options.ascii))
    throw_usage("--record-markers applies to binary Plot3D only");
  if (options.multi_block && !plot3d) throw_usage("--multi-block applies to Plot3D only");
  if (options.iblank && !plot3d) throw_usage("--iblank applies to Plot3D only");
  if (options.base64 && (!vtk || options.ascii))
    throw_usage("--base64 applies to binary VTK (vts, vtm) only");
  if (options.cgns_fields && !cgns) throw_usage("--cgns-fields applies to CGNS only");
  if (has_cell_fields && plot3d)
    throw_usage("--quality: a Plot3D grid file has no place for cell fields; use vts, vtm or cgns");
}

std::vector<std::string> export_grids(const std::vector<ExportBlock>& blocks,
                                      const std::string& output, const ExportOptions& options) {
  bool has_cell_fields = false;
  for (const ExportBlock& block : blocks) has_cell_fields |= !block.cell_fields.empty();
  check_export_options(options, blocks.size(), has_cell_fields);
  const ByteOrder order = options.byte_order.value_or(ByteOrder::little_endian);
  switch (options.format) {
  case ExportFormat::plot3d: {
    Plot3dLayout layout;
    layout.encoding = options.ascii ? Plot3dEncoding::ascii : Plot3dEncoding::binary;
    layout.precision = options.precision;
    layout.byte_order = order;
    layout.record_markers = options.record_markers;
    layout.blocks = options.multi_block ? Plot3dBlocks::multiple : Plot3dBlocks::automatic;
    layout.iblank = options.iblank;
    write_plot3d(blocks, output, layout);
    return {output};
  }
  case ExportFormat::vts:
  case ExportFormat::vtm: {
    VtkOptions vtk;
    vtk.encoding = options.ascii    ? VtkEncoding::ascii
                   : options.base64 ? VtkEncoding::base64
                                    : VtkEncoding::raw;
    vtk.precision = options.precision;
    vtk.byte_order = order;
    if (options.format == ExportFormat::vts) {
      write_vts(blocks[0], output, vtk);
      return {output};
    }
    std::vector<std::string> written = write_vtm(blocks, output, vtk);
    written.push_back(output);
    return written;
  }
  case ExportFormat::cgns: {
    CgnsOptions cgns;
    cgns.precision = options.precision;
    cgns.fields_node = options.cgns_fields.value_or(CgnsFieldsNode::flow_solution);
    write_cgns(blocks, output, cgns);
    return {output};
  }
  }
  return {};
}

} // namespace sg::io
