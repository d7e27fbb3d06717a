#include "surfgrid/io/plot3d.h"

#include "export_bytes.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

namespace sg::io {
namespace {

using detail::load_binary;

std::string read_whole_file(const std::string& path) {
  std::string data = read_file_bytes(path);
  if (data.empty()) throw_bad_input(path, "", "empty file");
  return data;
}

bool looks_like_text(const std::string& data) {
  for (char c : data) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!(u == '\n' || u == '\r' || u == '\t' || (u >= 0x20 && u < 0x7f))) return false;
  }
  return true;
}

// Node counts per block; call only on plausible_dims() (no overflow).
std::vector<int64_t> node_counts(const std::vector<int64_t>& dims) {
  std::vector<int64_t> counts;
  for (size_t b = 0; b + 2 < dims.size(); b += 3)
    counts.push_back(dims[b] * dims[b + 1] * dims[b + 2]);
  return counts;
}

// Dimensions a real file could have: positive, and at most 2^40 nodes per block (checked without
// overflowing: garbage read as dimensions is the common case while detecting the layout).
bool plausible_dims(const std::vector<int64_t>& dims) {
  constexpr int64_t max_nodes = int64_t(1) << 40;
  for (size_t b = 0; b + 2 < dims.size(); b += 3) {
    int64_t nodes = 1;
    for (size_t k = b; k < b + 3; ++k) {
      if (dims[k] < 1 || dims[k] > max_nodes / nodes) return false;
      nodes *= dims[k];
    }
  }
  return true;
}

std::vector<Plot3dBlock> empty_blocks(const std::vector<int64_t>& dims) {
  std::vector<Plot3dBlock> blocks(dims.size() / 3);
  for (size_t b = 0; b < blocks.size(); ++b) {
    blocks[b].ni = int(dims[3 * b]);
    blocks[b].nj = int(dims[3 * b + 1]);
    blocks[b].nk = int(dims[3 * b + 2]);
  }
  return blocks;
}

// ---- ASCII -------------------------------------------------------------------------------------

// A formatted file as runs "count*value", before expansion: a repeat count is only expanded once
// the header has shown that many numbers can belong to the file.
struct AsciiRun {
  size_t count = 1;
  double value = 0;
  size_t line = 1;
};

std::vector<AsciiRun> ascii_runs(const std::string& data, const std::string& path) {
  std::vector<AsciiRun> runs;
  size_t line = 1, pos = 0;
  while (pos < data.size()) {
    const char c = data[pos];
    if (c == '\n') ++line;
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',') {
      ++pos;
      continue;
    }
    size_t end = pos;
    while (end < data.size() && !std::strchr(" \t\r\n,", data[end])) ++end;
    std::string token = data.substr(pos, end - pos);
    pos = end;
    AsciiRun run;
    run.line = line;
    if (const size_t star = token.find('*'); star != std::string::npos) {
      char* stop = nullptr;
      const long long repeat = std::strtoll(token.c_str(), &stop, 10);
      if (stop != token.c_str() + star || repeat < 1)
        throw_bad_input(path, "line " + std::to_string(line),
                        "bad repeat count in '" + token + "'");
      run.count = size_t(repeat); // strtoll saturates; the header limit below catches it
      token = token.substr(star + 1);
    }
    for (char& t : token)
      if (t == 'd' || t == 'D') t = 'e';
    const char* first = token.data();
    if (!token.empty() && token[0] == '+') ++first; // from_chars rejects a leading '+'
    const auto [ptr, ec] = std::from_chars(first, token.data() + token.size(), run.value);
    if (ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(run.value))
      throw_bad_input(path, "line " + std::to_string(line), "not a number: '" + token + "'");
    runs.push_back(run);
  }
  return runs;
}

// The first `count` numbers of the runs (fewer if the file has fewer).
std::vector<double> leading_numbers(const std::vector<AsciiRun>& runs, size_t count) {
  std::vector<double> out;
  for (const AsciiRun& r : runs) {
    const size_t take = std::min(r.count, count - out.size());
    out.insert(out.end(), take, r.value);
    if (out.size() == count) break;
  }
  return out;
}

bool integer_value(double v, int64_t& out);

// The most numbers a file with this header can hold: the header and x, y, z and an iblank per
// node, under the larger of the two plausible header forms (with and without a block count).
// 0 when neither form is plausible (the header check refuses the file later).
size_t ascii_number_limit(const std::vector<AsciiRun>& runs) {
  size_t limit = 0;
  for (bool multi : {false, true}) {
    const std::vector<double> head = leading_numbers(runs, 1);
    int64_t blocks = 1;
    if (multi && (head.empty() || !integer_value(head[0], blocks) || blocks < 1 ||
                  blocks > (int64_t(1) << 20)))
      continue;
    const size_t header = (multi ? 1 : 0) + 3 * size_t(blocks);
    const std::vector<double> numbers = leading_numbers(runs, header);
    if (numbers.size() < header) continue;
    std::vector<int64_t> dims(3 * size_t(blocks));
    bool ok = true;
    for (size_t d = 0; d < dims.size() && ok; ++d)
      ok = integer_value(numbers[header - dims.size() + d], dims[d]);
    if (!ok || !plausible_dims(dims)) continue;
    size_t nodes = 0;
    for (size_t b = 0; b < dims.size(); b += 3)
      nodes += size_t(dims[b] * dims[b + 1] * dims[b + 2]);
    limit = std::max(limit, header + 4 * nodes);
  }
  return limit;
}

// All numbers of a formatted file; Fortran "1.5D+00" exponents and "r*value" repeats expanded,
// never beyond what the header allows (a repeat count of 10^20 is refused, not allocated).
std::vector<double> ascii_numbers(const std::string& data, const std::string& path) {
  const std::vector<AsciiRun> runs = ascii_runs(data, path);
  // Without a plausible header the file is refused later; expanding a few numbers lets that
  // check say what is wrong. Plain numbers are backed by bytes of the file: only repeats are
  // bounded.
  // A real grid spends bytes on at least its x and y (distinct per node); repeats compress only
  // constant z and iblank. So 8 numbers per byte of the file is generous for any real file, and
  // keeps "1000 1000 1000 3000000000*0" (a header claiming 10^9 nodes) from allocating 24 GB.
  const size_t per_byte_limit = 8 * data.size() + 4096;
  const size_t limit = std::min(std::max<size_t>(ascii_number_limit(runs), 64), per_byte_limit);
  size_t total = 0;
  for (const AsciiRun& r : runs) {
    if (r.count > 1 && r.count > limit - std::min(total, limit))
      throw_bad_input(path, "line " + std::to_string(r.line),
                      "repeat count " + std::to_string(r.count) + " runs past the " +
                          std::to_string(limit) +
                          " numbers that the header's dimensions and the file's size allow (" +
                          "at most 8 numbers per byte)");
    total += r.count;
  }
  std::vector<double> numbers;
  numbers.reserve(total);
  for (const AsciiRun& r : runs) numbers.insert(numbers.end(), r.count, r.value);
  return numbers;
}

bool integer_value(double v, int64_t& out) {
  if (!(v == std::floor(v)) || std::fabs(v) > 9e15) return false;
  out = int64_t(v);
  return true;
}

// Try the header at numbers[0..]: returns the dims and the index of the first coordinate.
bool ascii_header(const std::vector<double>& numbers, bool multi, std::vector<int64_t>& dims,
                  size_t& data_start) {
  size_t k = 0;
  int64_t nblocks = 1;
  if (multi) {
    if (numbers.empty() || !integer_value(numbers[0], nblocks) || nblocks < 1) return false;
    k = 1;
  }
  if (numbers.size() < k + 3 * size_t(nblocks)) return false;
  dims.assign(3 * size_t(nblocks), 0);
  for (size_t d = 0; d < dims.size(); ++d)
    if (!integer_value(numbers[k + d], dims[d])) return false;
  if (!plausible_dims(dims)) return false;
  data_start = k + dims.size();
  return true;
}

Plot3dFile read_ascii(const std::string& data, const std::string& path) {
  const std::vector<double> numbers = ascii_numbers(data, path);
  // The multi-block form first: Chimera Grid Tools and most solvers write it.
  for (bool multi : {true, false}) {
    std::vector<int64_t> dims;
    size_t start = 0;
    if (!ascii_header(numbers, multi, dims, start)) continue;
    int64_t total = 0;
    for (int64_t n : node_counts(dims))
      if ((total += n) > int64_t(numbers.size())) break; // more nodes than numbers: no overflow
    const size_t rest = numbers.size() - start;
    bool iblank;
    if (rest == size_t(3 * total))
      iblank = false;
    else if (rest == size_t(4 * total))
      iblank = true;
    else
      continue;
    Plot3dFile file;
    file.layout.encoding = Plot3dEncoding::ascii;
    file.layout.blocks = multi ? Plot3dBlocks::multiple : Plot3dBlocks::single;
    file.layout.iblank = iblank;
    file.blocks = empty_blocks(dims);
    size_t k = start;
    for (Plot3dBlock& block : file.blocks) {
      const size_t n = block.node_count();
      for (std::vector<double>* c : {&block.x, &block.y, &block.z}) {
        c->assign(numbers.begin() + long(k), numbers.begin() + long(k + n));
        k += n;
      }
      if (iblank) {
        block.iblank.resize(n);
        for (size_t m = 0; m < n; ++m) {
          int64_t flag;
          if (!integer_value(numbers[k + m], flag))
            throw_bad_input(path, "block " + std::to_string(&block - &file.blocks[0] + 1),
                            "iblank value is not an integer");
          block.iblank[m] = int(flag);
        }
        k += n;
      }
    }
    return file;
  }
  throw_bad_input(path, "",
                  "text file with " + std::to_string(numbers.size()) +
                      " numbers matches no Plot3D layout (block count, ni nj nk per block, then "
                      "x, y, z [, iblank] for every node)");
}

// ---- binary ------------------------------------------------------------------------------------

// Coordinates (and iblank) of all blocks, stored back to back from `payload`.
void decode_block_data(const char* payload, const std::vector<int64_t>& dims,
                       const Plot3dLayout& layout, std::vector<Plot3dBlock>& blocks) {
  blocks = empty_blocks(dims);
  const char* p = payload;
  for (Plot3dBlock& block : blocks) {
    const size_t n = block.node_count();
    for (std::vector<double>* c : {&block.x, &block.y, &block.z}) {
      c->resize(n);
      if (layout.precision == Precision::double_precision) {
        for (size_t m = 0; m < n; ++m, p += 8) (*c)[m] = load_binary<double>(p, layout.byte_order);
      } else {
        for (size_t m = 0; m < n; ++m, p += 4) (*c)[m] = load_binary<float>(p, layout.byte_order);
      }
    }
    if (layout.iblank) {
      block.iblank.resize(n);
      for (size_t m = 0; m < n; ++m, p += 4)
        block.iblank[m] = load_binary<int32_t>(p, layout.byte_order);
    }
  }
}

// The precision and iblank for which `bytes` of data hold exactly `nodes` nodes.
bool match_data_size(uint64_t bytes, uint64_t nodes, Plot3dLayout& layout) {
  if (nodes > bytes) return false; // also keeps nodes * per_node below overflow
  for (Precision precision : {Precision::double_precision, Precision::single_precision})
    for (bool iblank : {false, true}) {
      const uint64_t per_node =
          3 * (precision == Precision::double_precision ? 8 : 4) + (iblank ? 4 : 0);
      if (bytes == nodes * per_node) {
        layout.precision = precision;
        layout.iblank = iblank;
        return true; // per-node sizes 24, 28, 12, 16 are distinct: the match is unique
      }
    }
  return false;
}

struct Record {
  size_t offset, size; // of the payload
};

// Split the file into Fortran sequential records in byte order `order`; false if it is not one.
bool split_records(const std::string& data, ByteOrder order, std::vector<Record>& records) {
  records.clear();
  size_t pos = 0;
  while (pos < data.size()) {
    if (pos + 4 > data.size()) return false;
    const int32_t size = load_binary<int32_t>(data.data() + pos, order);
    if (size < 0 || pos + 8 + size_t(size) > data.size()) return false;
    if (load_binary<int32_t>(data.data() + pos + 4 + size, order) != size) return false;
    records.push_back({pos + 4, size_t(size)});
    pos += 8 + size_t(size);
  }
  return true;
}

bool read_with_markers(const std::string& data, ByteOrder order, Plot3dFile& file) {
  std::vector<Record> records;
  if (!split_records(data, order, records) || records.size() < 2) return false;
  Plot3dLayout layout;
  layout.byte_order = order;
  layout.record_markers = true;
  size_t r = 0;
  int64_t nblocks = 1;
  if (records[0].size == 4) {
    layout.blocks = Plot3dBlocks::multiple;
    nblocks = load_binary<int32_t>(data.data() + records[0].offset, order);
    if (nblocks < 1) return false;
    r = 1;
  } else {
    layout.blocks = Plot3dBlocks::single;
  }
  if (r >= records.size() || records[r].size != size_t(12 * nblocks)) return false;
  std::vector<int64_t> dims(size_t(3 * nblocks));
  for (size_t d = 0; d < dims.size(); ++d)
    dims[d] = load_binary<int32_t>(data.data() + records[r].offset + 4 * d, order);
  if (!plausible_dims(dims)) return false;
  // The data records, back to back: one per block by the convention, but some writers give x, y
  // and z records of their own.
  std::string payload;
  for (++r; r < records.size(); ++r) payload.append(data, records[r].offset, records[r].size);
  uint64_t nodes = 0;
  for (int64_t n : node_counts(dims))
    if ((nodes += uint64_t(n)) > data.size()) return false;
  if (!match_data_size(payload.size(), nodes, layout)) return false;
  file.layout = layout;
  decode_block_data(payload.data(), dims, layout, file.blocks);
  return true;
}

bool read_without_markers(const std::string& data, ByteOrder order, bool multi, Plot3dFile& file) {
  Plot3dLayout layout;
  layout.byte_order = order;
  layout.blocks = multi ? Plot3dBlocks::multiple : Plot3dBlocks::single;
  size_t pos = 0;
  int64_t nblocks = 1;
  if (multi) {
    if (data.size() < 4) return false;
    nblocks = load_binary<int32_t>(data.data(), order);
    if (nblocks < 1 || uint64_t(nblocks) > data.size() / 12) return false;
    pos = 4;
  }
  if (data.size() < pos + 12 * size_t(nblocks)) return false;
  std::vector<int64_t> dims(size_t(3 * nblocks));
  for (size_t d = 0; d < dims.size(); ++d)
    dims[d] = load_binary<int32_t>(data.data() + pos + 4 * d, order);
  if (!plausible_dims(dims)) return false;
  pos += 12 * size_t(nblocks);
  uint64_t nodes = 0;
  for (int64_t n : node_counts(dims))
    if ((nodes += uint64_t(n)) > data.size()) return false;
  if (!match_data_size(data.size() - pos, nodes, layout)) return false;
  file.layout = layout;
  decode_block_data(data.data() + pos, dims, layout, file.blocks);
  return true;
}

const char* order_name(ByteOrder order) {
  return order == ByteOrder::little_endian ? "little-endian" : "big-endian";
}

Plot3dFile read_binary(const std::string& data, const std::string& path) {
  Plot3dFile file;
  for (ByteOrder order : {ByteOrder::little_endian, ByteOrder::big_endian})
    if (read_with_markers(data, order, file)) return file;
  std::vector<Plot3dFile> matches;
  std::vector<std::string> names;
  for (ByteOrder order : {ByteOrder::little_endian, ByteOrder::big_endian})
    for (bool multi : {true, false})
      if (read_without_markers(data, order, multi, file)) {
        matches.push_back(std::move(file));
        names.push_back(std::string(order_name(order)) +
                        (multi ? " multi-block" : " single-block"));
      }
  if (matches.size() == 1) return std::move(matches[0]);
  if (matches.size() > 1)
    throw_bad_input(path, "",
                    "ambiguous Plot3D layout: reads as " + names[0] + " and as " + names[1]);
  std::ostringstream why;
  why << "binary file of " << data.size()
      << " bytes matches no Plot3D layout (no consistent Fortran record markers; first integer "
      << load_binary<int32_t>(data.data(), ByteOrder::little_endian) << " little-endian, "
      << load_binary<int32_t>(data.data(), ByteOrder::big_endian)
      << " big-endian; header and node count disagree with the file size)";
  if (data.size() < 4) why.str("file too short for a Plot3D header");
  throw_bad_input(path, "", why.str());
}

} // namespace

Plot3dFile read_plot3d(const std::string& path) {
  const std::string data = read_whole_file(path);
  return looks_like_text(data) ? read_ascii(data, path) : read_binary(data, path);
}

std::vector<Grid> plot3d_surface_grids(const Plot3dFile& file, const std::string& path,
                                       const std::string& units) {
  std::vector<Grid> grids;
  for (size_t b = 0; b < file.blocks.size(); ++b) {
    const Plot3dBlock& block = file.blocks[b];
    if (block.nk != 1 || block.ni < 2 || block.nj < 2)
      throw_bad_input(path, "block " + std::to_string(b + 1),
                      "is " + std::to_string(block.ni) + "x" + std::to_string(block.nj) + "x" +
                          std::to_string(block.nk) +
                          ", not a surface grid ni x nj x 1 (ni, nj >= 2)");
    Grid g;
    g.ni = block.ni;
    g.nj = block.nj;
    g.units = units;
    g.x = block.x;
    g.y = block.y;
    g.z = block.z;
    g.u.resize(g.node_count());
    g.v.resize(g.node_count());
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) {
        g.u[size_t(g.index(i, j))] = double(i) / double(g.ni - 1);
        g.v[size_t(g.index(i, j))] = double(j) / double(g.nj - 1);
      }
    grids.push_back(std::move(g));
  }
  return grids;
}

} // namespace sg::io
