// export_grids: the entry point of sg-export: grid blocks to Plot3D, VTK (.vts / .vtm) or CGNS.
//
// In: blocks (export_block.h: grids ni x nj, i fastest, x,y,z in grid units, u,v on the patch,
// optional cell fields, e.g. the metrics of quality/cell_metric_fields.h), the output path and
// ExportOptions (field names match the flags of sg-export). Out: the file(s), each written
// atomically; for vtm, the .vts files beside the .vtm. Returns the paths written.
// check_export_options() refuses contradictory or inapplicable choices (a usage error, exit 1):
// more than one block for vts; byte order for ASCII or CGNS; record markers, iblank or
// multi-block outside binary/any Plot3D; base64 outside VTK; cell fields for Plot3D (it has no
// place for them); CGNS fields node outside CGNS. Errors: sg::Error(Usage) from
// check_export_options, (BadInput) for bad blocks, (Output) if a file cannot be written.
// Cost: O(nodes) per format. See also: export_plot3d.h, export_vtk.h, export_cgns.h,
// docs/exports.md, docs/tools/sg-export.md.
#pragma once

#include "surfgrid/io/export_block.h"
#include "surfgrid/io/export_cgns.h"

#include <optional>
#include <string>
#include <vector>

namespace sg::io {

enum class ExportFormat { plot3d, vts, vtm, cgns };

struct ExportOptions {
  ExportFormat format = ExportFormat::plot3d;        // --format
  bool ascii = false;                                // --ascii (else binary; CGNS is always binary)
  Precision precision = Precision::double_precision; // --precision double|single
  std::optional<ByteOrder> byte_order;               // --byte-order little|big (default little)
  bool record_markers = false;                       // --record-markers (binary Plot3D)
  bool multi_block = false; // --multi-block (Plot3D: the block count even for one block)
  bool iblank = false;      // --iblank (Plot3D: an iblank array, all 1)
  bool base64 = false;      // --base64 (VTK: inline base64 instead of raw appended data)
  std::optional<CgnsFieldsNode> cgns_fields; // --cgns-fields flow-solution|discrete-data
};

/// "plot3d", "vts", "vtm", "cgns" -> the format; anything else is a usage error.
ExportFormat parse_export_format(const std::string& name);

/// Throws sg::Error(Usage) for the combinations listed above.
void check_export_options(const ExportOptions& options, size_t block_count, bool has_cell_fields);

std::vector<std::string> export_grids(const std::vector<ExportBlock>& blocks,
                                      const std::string& output, const ExportOptions& options);

} // namespace sg::io
