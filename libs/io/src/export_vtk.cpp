#include "surfgrid/io/export_vtk.h"

#include "surfgrid/core/xml_escaped.h"

#include "export_bytes.h"
#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"

#include <cstdint>
#include <ostream>

namespace sg::io {
namespace {

struct Array {
  std::string name;
  int components = 1;
  std::vector<double> values; // interleaved components
};

// The bytes VTK expects of a binary array: a UInt64 byte count (header_type="UInt64"), then the
// values, all in the file's byte order.
std::vector<char> binary_array(const Array& array, const VtkOptions& options) {
  std::vector<char> bytes;
  const size_t real_size = options.precision == Precision::double_precision ? 8 : 4;
  detail::append_binary<uint64_t>(bytes, uint64_t(array.values.size() * real_size),
                                  options.byte_order);
  detail::append_reals(bytes, array.values, options.precision, options.byte_order);
  return bytes;
}

void write_array(std::ostream& out, const Array& array, const VtkOptions& options,
                 uint64_t& appended_offset, const std::string& indent) {
  out << indent << "<DataArray type=\""
      << (options.precision == Precision::double_precision ? "Float64" : "Float32") << "\" Name=\""
      << xml_escaped(array.name) << "\"";
  if (array.components != 1) out << " NumberOfComponents=\"" << array.components << "\"";
  switch (options.encoding) {
  case VtkEncoding::raw: {
    out << " format=\"appended\" offset=\"" << appended_offset << "\"/>\n";
    const size_t real_size = options.precision == Precision::double_precision ? 8 : 4;
    appended_offset += 8 + array.values.size() * real_size;
    return;
  }
  case VtkEncoding::base64:
    // Uncompressed inline data: header and values are one base64 stream (vtkXMLDataParser
    // decodes them in one go; only compressed data encodes the header separately).
    out << " format=\"binary\">\n"
        << indent << "  " << detail::base64(binary_array(array, options)) << "\n";
    break;
  case VtkEncoding::ascii: {
    out << " format=\"ascii\">\n";
    const size_t per_line = array.components == 1 ? 6 : size_t(array.components);
    for (size_t n = 0; n < array.values.size(); ++n) {
      if (n % per_line == 0) out << indent << "  ";
      out << detail::real_text(array.values[n], options.precision);
      out << ((n + 1) % per_line == 0 || n + 1 == array.values.size() ? '\n' : ' ');
    }
    break;
  }
  }
  out << indent << "</DataArray>\n";
}

void write_vts_file(const ExportBlock& block, const std::string& path, const VtkOptions& options) {
  const Grid& g = *block.grid;
  std::vector<Array> point_arrays = {{"u", 1, g.u}, {"v", 1, g.v}};
  std::vector<Array> cell_arrays;
  for (const CellField& field : block.cell_fields)
    cell_arrays.push_back({field.name, 1, field.values});
  Array points{"Points", 3, {}};
  points.values.resize(3 * g.node_count());
  for (size_t n = 0; n < g.node_count(); ++n) {
    points.values[3 * n] = g.x[n];
    points.values[3 * n + 1] = g.y[n];
    points.values[3 * n + 2] = g.z[n];
  }

  AtomicFile file(path, true);
  std::ostream& out = file.stream();
  const std::string extent =
      "0 " + std::to_string(g.ni - 1) + " 0 " + std::to_string(g.nj - 1) + " 0 0";
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\""
      << (options.byte_order == ByteOrder::little_endian ? "LittleEndian" : "BigEndian")
      << "\" header_type=\"UInt64\">\n"
      << "  <StructuredGrid WholeExtent=\"" << extent << "\">\n"
      << "    <Piece Extent=\"" << extent << "\">\n";
  uint64_t offset = 0;
  out << "      <PointData Scalars=\"u\">\n";
  for (const Array& array : point_arrays) write_array(out, array, options, offset, "        ");
  out << "      </PointData>\n";
  if (!cell_arrays.empty()) {
    out << "      <CellData Scalars=\"" << xml_escaped(cell_arrays[0].name) << "\">\n";
    for (const Array& array : cell_arrays) write_array(out, array, options, offset, "        ");
    out << "      </CellData>\n";
  }
  out << "      <Points>\n";
  write_array(out, points, options, offset, "        ");
  out << "      </Points>\n"
      << "    </Piece>\n"
      << "  </StructuredGrid>\n";
  if (options.encoding == VtkEncoding::raw) {
    out << "  <AppendedData encoding=\"raw\">\n   _";
    // Same order as the offsets were handed out above.
    for (const std::vector<Array>* group : {&point_arrays, &cell_arrays})
      for (const Array& array : *group) {
        const std::vector<char> bytes = binary_array(array, options);
        out.write(bytes.data(), std::streamsize(bytes.size()));
      }
    const std::vector<char> bytes = binary_array(points, options);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out << "\n  </AppendedData>\n";
  }
  out << "</VTKFile>\n";
  file.commit();
}

std::string directory_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string stem_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name.resize(dot);
  return name;
}

} // namespace

void write_vts(const ExportBlock& block, const std::string& path, const VtkOptions& options) {
  validate_export_blocks({block}, path);
  write_vts_file(block, path, options);
}

std::vector<std::string> write_vtm(const std::vector<ExportBlock>& blocks, const std::string& path,
                                   const VtkOptions& options) {
  validate_export_blocks(blocks, path);
  const std::string directory = directory_of(path), stem = stem_of(path);
  std::vector<std::string> names, written;
  for (size_t b = 0; b < blocks.size(); ++b) {
    names.push_back(stem + "_" + std::to_string(b) + ".vts");
    written.push_back(directory + names.back());
    write_vts_file(blocks[b], written.back(), options);
  }
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out << "<?xml version=\"1.0\"?>\n"
            << "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\""
            << (options.byte_order == ByteOrder::little_endian ? "LittleEndian" : "BigEndian")
            << "\" header_type=\"UInt64\">\n"
            << "  <vtkMultiBlockDataSet>\n";
        for (size_t b = 0; b < blocks.size(); ++b)
          out << "    <DataSet index=\"" << b << "\" name=\""
              << xml_escaped(blocks[b].name.empty() ? "block" + std::to_string(b + 1)
                                                    : blocks[b].name)
              << "\" file=\"" << xml_escaped(names[b]) << "\"/>\n";
        out << "  </vtkMultiBlockDataSet>\n"
            << "</VTKFile>\n";
      },
      true);
  return written;
}

} // namespace sg::io
