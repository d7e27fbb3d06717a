// The grid file (.sgrid): docs/formats.md "Grid file".
//
// A one-line JSON header, then the node data field by field (all u, then v, x, y, z), i fastest:
// 8-byte little-endian IEEE doubles ("binary-le") or one %.17g number per line ("text").
// Both read and write whole fields at once: a 1000x1000 grid (40 MB binary) is one read, one
// memcpy per field and one finiteness pass (bench/io prints the measured figures).
#include "surfgrid/io/grid.h"

#include "surfgrid/io/file_kind.h"

#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <fcntl.h>    // open
#include <sys/mman.h> // madvise
#include <sys/stat.h> // fstat
#include <unistd.h>   // pread, close

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>

namespace sg::io {
namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kFormatName = "surfgrid-grid";
constexpr int kVersion = 1;
constexpr const char* kFieldNames[5] = {"u", "v", "x", "y", "z"};

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
constexpr bool kHostIsLittleEndian = false;
#else
constexpr bool kHostIsLittleEndian = true;
#endif

void byte_swap_doubles(double* data, size_t count) {
  for (size_t k = 0; k < count; ++k) {
    std::uint64_t u;
    std::memcpy(&u, data + k, 8);
    u = __builtin_bswap64(u);
    std::memcpy(data + k, &u, 8);
  }
}

const char* side_kind_name(SideKind kind) {
  switch (kind) {
  case SideKind::polyline:
    return "polyline";
  case SideKind::line:
    return "line";
  case SideKind::curves:
    return "curves";
  case SideKind::degenerate:
    return "degenerate";
  case SideKind::periodic:
    return "periodic";
  }
  return "polyline";
}

bool side_kind_from_name(const std::string& name, SideKind& kind) {
  for (SideKind k : {SideKind::polyline, SideKind::line, SideKind::curves, SideKind::degenerate,
                     SideKind::periodic})
    if (name == side_kind_name(k)) {
      kind = k;
      return true;
    }
  return false;
}

std::array<std::vector<double>*, 5> fields_of(Grid& g) {
  return {&g.u, &g.v, &g.x, &g.y, &g.z};
}
std::array<const std::vector<double>*, 5> fields_of(const Grid& g) {
  return {&g.u, &g.v, &g.x, &g.y, &g.z};
}

std::string node_place(const Grid& g, size_t k, int field) {
  return "node (" + std::to_string(k % size_t(g.ni)) + "," + std::to_string(k / size_t(g.ni)) +
         "), field " + kFieldNames[field];
}

// ---------------------------------------------------------------------------------------------
// Header.

class HeaderReader {
public:
  explicit HeaderReader(const std::string& file) : file_(file) {}
  [[noreturn]] void fail(const std::string& member, const std::string& reason) const {
    throw_bad_input(file_, "header" + (member.empty() ? std::string() : " " + member), reason);
  }
  const Json& member(const Json& obj, const char* key, const std::string& place) const {
    if (!obj.is_object()) fail(place, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(place, std::string("missing member \"") + key + "\"");
    return *it;
  }
  int integer(const Json& obj, const char* key, const std::string& place) const {
    const Json& j = member(obj, key, place);
    const std::string here = place + "/" + key;
    if (!j.is_number_integer()) fail(here, "expected an integer");
    if (j.is_number_unsigned()
            ? j.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<int>::max())
            : (j.get<std::int64_t>() > std::numeric_limits<int>::max() ||
               j.get<std::int64_t>() < std::numeric_limits<int>::min()))
      fail(here, "integer out of range (" + j.dump() + ")");
    return j.get<int>();
  }
  double number(const Json& obj, const char* key, const std::string& place) const {
    const Json& j = member(obj, key, place);
    const std::string here = place + "/" + key;
    if (j.is_null()) fail(here, "null where a number is expected (NaN and Inf are not allowed)");
    if (!j.is_number()) fail(here, "expected a number");
    const double d = j.get<double>();
    if (!std::isfinite(d)) fail(here, "number is not finite");
    return d;
  }
  bool boolean(const Json& obj, const char* key, const std::string& place) const {
    const Json& j = member(obj, key, place);
    if (!j.is_boolean()) fail(place + "/" + key, "expected true or false");
    return j.get<bool>();
  }
  std::string string(const Json& obj, const char* key, const std::string& place) const {
    const Json& j = member(obj, key, place);
    if (!j.is_string()) fail(place + "/" + key, "expected a string");
    return j.get<std::string>();
  }

private:
  const std::string& file_;
};

struct Header {
  Grid grid; // sizes and metadata, no node data yet
  GridEncoding encoding = GridEncoding::binary;
};

Header parse_header(const std::string& line, const std::string& file) {
  HeaderReader r(file);
  Json h;
  try {
    h = Json::parse(line);
  } catch (const Json::exception& e) {
    const std::string what = e.what();
    const size_t bracket = what.find("] ");
    r.fail("", "the first line is not a JSON header: " +
                   (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
  if (!h.is_object()) r.fail("", "the first line is not a JSON object");
  const std::string format = r.string(h, "format", "");
  if (format != kFormatName)
    r.fail("/format", "format \"" + format + "\" is not \"" + kFormatName + "\"");
  const int version = r.integer(h, "version", "");
  if (version != kVersion)
    r.fail("/version", "unsupported version " + std::to_string(version) + " (this reader reads " +
                           std::to_string(kVersion) + ")");
  Header out;
  Grid& g = out.grid;
  g.ni = r.integer(h, "ni", "");
  g.nj = r.integer(h, "nj", "");
  if (g.ni < 2) r.fail("/ni", "ni = " + std::to_string(g.ni) + " < 2");
  if (g.nj < 2) r.fail("/nj", "nj = " + std::to_string(g.nj) + " < 2");
  const Json& patch = r.member(h, "patch", "");
  g.patch_id = r.integer(patch, "id", "/patch");
  if (g.patch_id < 0) r.fail("/patch/id", "negative patch id");
  g.patch_hash = r.string(patch, "hash", "/patch");
  if (!g.patch_hash.empty()) {
    bool hex = g.patch_hash.size() == 64;
    for (char c : g.patch_hash) hex = hex && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
    if (!hex) r.fail("/patch/hash", "not 64 lowercase hex digits (a SHA-256) or empty");
  }
  g.periodic_i = r.boolean(h, "periodic_i", "");
  g.periodic_j = r.boolean(h, "periodic_j", "");
  g.units = r.string(h, "units", "");
  if (g.units.empty()) r.fail("/units", "empty units");
  const Json& fields = r.member(h, "fields", "");
  if (!fields.is_array()) r.fail("/fields", "expected an array");
  for (size_t k = 0; k < fields.size(); ++k) {
    const std::string name =
        fields[k].is_string() ? fields[k].get<std::string>() : fields[k].dump();
    if (k >= 5 || name != kFieldNames[k])
      r.fail("/fields/" + std::to_string(k),
             "unknown field " + name + " (version 1 holds exactly u, v, x, y, z in this order)");
  }
  if (fields.size() != 5)
    r.fail("/fields", std::to_string(fields.size()) + " fields, expected u, v, x, y, z");
  const std::string encoding = r.string(h, "encoding", "");
  if (encoding == "binary-le")
    out.encoding = GridEncoding::binary;
  else if (encoding == "text")
    out.encoding = GridEncoding::text;
  else
    r.fail("/encoding", "unknown encoding \"" + encoding + "\" (binary-le or text)");
  const Json& sides = r.member(h, "sides", "");
  if (!sides.is_array() || sides.size() != 4)
    r.fail("/sides", "expected an array of 4 sides (imin, imax, jmin, jmax)");
  for (int s = 0; s < 4; ++s) {
    const std::string here = "/sides/" + std::to_string(s);
    const std::string kind = r.string(sides[s], "kind", here);
    if (!side_kind_from_name(kind, g.sides[s].kind))
      r.fail(here + "/kind",
             "unknown side kind \"" + kind + "\" (polyline, line, curves, degenerate, periodic)");
    const Json& segments = r.member(sides[s], "segments", here);
    if (!segments.is_array()) r.fail(here + "/segments", "expected an array");
    for (size_t k = 0; k < segments.size(); ++k) {
      const std::string sp = here + "/segments/" + std::to_string(k);
      SideSegment seg;
      seg.loop = r.integer(segments[k], "loop", sp);
      seg.use = r.integer(segments[k], "use", sp);
      if (seg.loop < 0 || seg.use < 0) r.fail(sp, "negative loop or use index");
      seg.t_from = r.number(segments[k], "t_from", sp);
      seg.t_to = r.number(segments[k], "t_to", sp);
      g.sides[s].segments.push_back(seg);
    }
    if (g.sides[s].kind == SideKind::curves && g.sides[s].segments.empty())
      r.fail(here + "/segments", "a side of kind \"curves\" needs at least one segment");
    if (auto it = sides[s].find("shared"); it != sides[s].end()) {
      const int n = s < 2 ? g.nj : g.ni;
      if (!it->is_array()) r.fail(here + "/shared", "expected an array of [first, last] ranges");
      for (const Json& range : *it) {
        if (!range.is_array() || range.size() != 2 || !range[0].is_number_integer() ||
            !range[1].is_number_integer())
          r.fail(here + "/shared", "expected [first, last] node index pairs");
        const int a = range[0].get<int>(), b = range[1].get<int>();
        if (a < 0 || b >= n || a >= b)
          r.fail(here + "/shared", "range [" + std::to_string(a) + ", " + std::to_string(b) +
                                       "] outside the side's nodes 0.." + std::to_string(n - 1));
        g.sides[s].shared.push_back({a, b});
      }
    }
  }
  if (auto it = h.find("block"); it != h.end()) {
    g.block_id = r.integer(*it, "id", "/block");
    if (g.block_id < 1) r.fail("/block/id", "block id < 1");
    g.block_name = r.string(*it, "name", "/block");
    g.blocks_file = r.string(*it, "file", "/block");
    g.blocks_hash = r.string(*it, "hash", "/block");
  }
  return out;
}

std::string format_header(const Grid& g, GridEncoding encoding) {
  Json h;
  h["format"] = kFormatName;
  h["version"] = kVersion;
  h["ni"] = g.ni;
  h["nj"] = g.nj;
  h["patch"] = {{"id", g.patch_id}, {"hash", g.patch_hash}};
  h["periodic_i"] = g.periodic_i;
  h["periodic_j"] = g.periodic_j;
  h["units"] = g.units;
  h["fields"] = {"u", "v", "x", "y", "z"};
  h["encoding"] = encoding == GridEncoding::binary ? "binary-le" : "text";
  Json sides = Json::array();
  for (const GridSide& side : g.sides) {
    Json segments = Json::array();
    for (const SideSegment& s : side.segments)
      segments.push_back(
          {{"loop", s.loop}, {"use", s.use}, {"t_from", s.t_from}, {"t_to", s.t_to}});
    Json sj = {{"kind", side_kind_name(side.kind)}, {"segments", std::move(segments)}};
    if (!side.shared.empty()) {
      Json shared = Json::array();
      for (const auto& r : side.shared) shared.push_back({r[0], r[1]});
      sj["shared"] = std::move(shared);
    }
    sides.push_back(std::move(sj));
  }
  h["sides"] = std::move(sides);
  if (g.block_id > 0)
    h["block"] = {{"id", g.block_id},
                  {"name", g.block_name},
                  {"file", g.blocks_file},
                  {"hash", g.blocks_hash}};
  return h.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}

// Everything write_grid refuses, as an Output error naming the file and the place.
void check_writable(const Grid& g, const std::string& path) {
  auto fail = [&](const std::string& place, const std::string& reason) {
    throw Error(ErrorKind::Output, path, place, "refusing to write: " + reason);
  };
  if (g.ni < 2 || g.nj < 2)
    fail("", "grid size " + std::to_string(g.ni) + "x" + std::to_string(g.nj) +
                 " (each count must be at least 2)");
  const auto fields = fields_of(g);
  for (int f = 0; f < 5; ++f) {
    if (fields[f]->size() != g.node_count())
      fail(std::string("field ") + kFieldNames[f], std::to_string(fields[f]->size()) +
                                                       " values for " +
                                                       std::to_string(g.node_count()) + " nodes");
    const double* d = fields[f]->data();
    for (size_t k = 0; k < g.node_count(); ++k)
      if (!std::isfinite(d[k])) fail(node_place(g, k, f), "value is not finite");
  }
  if (g.patch_id < 0) fail("patch id", "negative");
  if (g.units.empty()) fail("units", "empty");
  for (int s = 0; s < 4; ++s)
    for (const SideSegment& seg : g.sides[s].segments)
      if (!std::isfinite(seg.t_from) || !std::isfinite(seg.t_to) || seg.loop < 0 || seg.use < 0)
        fail(std::string("side ") + side_name(Side(s)),
             "segment with a negative index or non-finite t");
}

// ---------------------------------------------------------------------------------------------
// Node data.

void check_finite(const Grid& g, const std::string& file, const std::string& where_prefix,
                  const std::function<std::string(size_t)>& where) {
  const auto fields = fields_of(g);
  for (int f = 0; f < 5; ++f) {
    const double* d = fields[f]->data();
    for (size_t k = 0; k < g.node_count(); ++k)
      if (!std::isfinite(d[k]))
        throw_bad_input(file, where_prefix + where(size_t(f) * g.node_count() + k),
                        node_place(g, k, f) + " is " + (std::isnan(d[k]) ? "NaN" : "infinite"));
  }
}

// Reserve `n` doubles and ask the kernel to back them with transparent huge pages (a hint; THP
// is "madvise" on Debian 12). Faulting in 40 MB of fresh 4 KiB pages was most of the cost of
// reading a 1M-node file: 0.75 s -> 0.25 s measured on the 2 loaded cores here.
void reserve_with_huge_pages(std::vector<double>& values, size_t n) {
  values.clear();
  values.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t(2) << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(values.data());
  const std::uintptr_t lo = (begin + huge - 1) & ~(huge - 1), hi = (begin + 8 * n) & ~(huge - 1);
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#endif
}

// `copy(offset, destination, count)` fills bytes [offset, offset + count) of the file.
using CopyBytes = std::function<void(size_t, char*, size_t)>;

void read_binary(Grid& g, size_t file_size, size_t offset, const std::string& file,
                 const CopyBytes& copy) {
  const size_t n = g.node_count();
  const size_t available = file_size - offset;
  // Compare by division: 40 * ni * nj can overflow 64 bits for absurd headers.
  if (available / 40 < n)
    throw_bad_input(file, "data",
                    "truncated: the header says " + std::to_string(g.ni) + "x" +
                        std::to_string(g.nj) + " nodes (" + std::to_string(n) +
                        " x 5 doubles) but only " + std::to_string(available) +
                        " bytes follow the header");
  if (available != 40 * n)
    throw_bad_input(file, "byte " + std::to_string(offset + 40 * n),
                    "trailing data: " + std::to_string(available - 40 * n) +
                        " bytes after the last node");
  auto fields = fields_of(g);
  for (int f = 0; f < 5; ++f) {
    reserve_with_huge_pages(*fields[f], n);
    fields[f]->resize(n);
    copy(offset + size_t(f) * n * 8, reinterpret_cast<char*>(fields[f]->data()), n * 8);
    if (!kHostIsLittleEndian) byte_swap_doubles(fields[f]->data(), n);
  }
  check_finite(g, file, "byte ", [&](size_t value) { return std::to_string(offset + 8 * value); });
}

void read_text(Grid& g, const std::string& bytes, size_t offset, const std::string& file) {
  const size_t n = g.node_count();
  const size_t count = 5 * n;
  const size_t available = bytes.size() - offset;
  // Each value takes at least 2 bytes ("0\n"): refuse before allocating for an absurd header.
  if (available / 2 + 1 < count)
    throw_bad_input(file, "data",
                    "truncated: the header says " + std::to_string(g.ni) + "x" +
                        std::to_string(g.nj) + " nodes (" + std::to_string(count) +
                        " numbers) but only " + std::to_string(available) +
                        " bytes follow the header");
  auto fields = fields_of(g);
  for (auto* f : fields) {
    reserve_with_huge_pages(*f, n);
    f->resize(n);
  }
  const char* p = bytes.data() + offset;
  const char* end = bytes.data() + bytes.size();
  auto line_place = [](size_t value) { return "line " + std::to_string(value + 2); };
  for (size_t value = 0; value < count; ++value) {
    const int f = int(value / n);
    const size_t k = value % n;
    if (p == end)
      throw_bad_input(file, line_place(value),
                      "truncated: " + std::to_string(value) + " of " + std::to_string(count) +
                          " numbers (" + node_place(g, k, f) + " missing)");
    double d = 0;
    const auto [next, ec] = std::from_chars(p, end, d);
    if (ec != std::errc() || next == p)
      throw_bad_input(file, line_place(value),
                      "not a number (" + node_place(g, k, f) + "): \"" +
                          std::string(p, std::find(p, std::min(end, p + 40), '\n')) + "\"");
    p = next;
    if (p != end && *p != '\n')
      throw_bad_input(file, line_place(value),
                      "unexpected characters after the number (" + node_place(g, k, f) +
                          "; one number per line)");
    if (p != end) ++p;
    (*fields[f])[k] = d;
  }
  if (p != end)
    throw_bad_input(file, line_place(count),
                    "trailing data after the last of " + std::to_string(count) + " numbers");
  check_finite(g, file, "", line_place);
}

void write_text_values(std::ostream& os, const std::vector<double>& values) {
  // %.17g via to_chars (same digits as printf, several times faster), flushed in 64 KiB blocks.
  std::string buffer;
  buffer.reserve(1 << 16);
  char number[40];
  for (double d : values) {
    const auto r = std::to_chars(number, number + sizeof number, d, std::chars_format::general, 17);
    buffer.append(number, r.ptr);
    buffer.push_back('\n');
    if (buffer.size() > (1 << 16) - 64) {
      os.write(buffer.data(), std::streamsize(buffer.size()));
      buffer.clear();
    }
  }
  os.write(buffer.data(), std::streamsize(buffer.size()));
}

} // namespace

void Grid::resize(int ni_, int nj_) {
  if (ni_ < 0 || nj_ < 0)
    throw Error(ErrorKind::Numerical, "", "Grid::resize",
                "negative size " + std::to_string(ni_) + "x" + std::to_string(nj_));
  ni = ni_;
  nj = nj_;
  // NaN marks a node not yet computed: write_grid refuses it, naming the node.
  const double unset = std::numeric_limits<double>::quiet_NaN();
  for (auto* f : fields_of(*this)) f->assign(node_count(), unset);
}

Grid parse_grid(const std::string& bytes, const std::string& path_for_messages) {
  const std::string& file = path_for_messages;
  expect_file_kind(file, bytes, FileKind::grid);
  const size_t newline = bytes.find('\n');
  if (newline == std::string::npos)
    throw_bad_input(file, "header",
                    bytes.empty() ? "empty file"
                                  : "truncated: no end of the header line (not a grid file?)");
  Header header = parse_header(bytes.substr(0, newline), file);
  Grid grid = std::move(header.grid);
  if (header.encoding == GridEncoding::binary)
    read_binary(grid, bytes.size(), newline + 1, file, [&](size_t at, char* to, size_t count) {
      std::memcpy(to, bytes.data() + at, count);
    });
  else
    read_text(grid, bytes, newline + 1, file);
  return grid;
}

Grid read_grid(const std::string& path) {
  // Binary data is read straight into the field vectors (no whole-file buffer): under load on
  // this 2-core machine the extra 40 MB copy of a 1M-node file cost as much as the read itself.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw_bad_input(path, "", std::string("cannot open: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) // pipes and the like: read it all
    return parse_grid(read_file_bytes(path), path);
  const size_t file_size = size_t(info.st_size);
  auto copy = [&](size_t at, char* to, size_t count) {
    while (count > 0) {
      const ssize_t got = ::pread(fd, to, count, off_t(at));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0)
        throw_bad_input(path, "byte " + std::to_string(at),
                        got < 0 ? std::string("cannot read: ") + std::strerror(errno)
                                : std::string("truncated while reading"));
      to += got;
      at += size_t(got);
      count -= size_t(got);
    }
  };
  {
    std::string head(std::min<size_t>(4096, file_size), '\0');
    copy(0, head.data(), head.size());
    expect_file_kind(path, head, FileKind::grid);
  }
  // The header line: read growing prefixes until its newline shows up.
  std::string prefix;
  size_t newline = std::string::npos;
  for (size_t want = 4096; newline == std::string::npos; want *= 4) {
    const size_t have = prefix.size();
    const size_t take = std::min(want, file_size) - have;
    prefix.resize(have + take);
    copy(have, prefix.data() + have, take);
    newline = prefix.find('\n', have);
    if (newline == std::string::npos && prefix.size() == file_size)
      return parse_grid(prefix, path); // no header line: let the common code say so
  }
  Header header = parse_header(prefix.substr(0, newline), path);
  if (header.encoding == GridEncoding::text) return parse_grid(read_file_bytes(path), path);
  Grid grid = std::move(header.grid);
  read_binary(grid, file_size, newline + 1, path, copy);
  return grid;
}

void write_grid(const Grid& grid, const std::string& path, GridEncoding encoding) {
  stage_grid(grid, path, encoding)->commit();
}

std::unique_ptr<AtomicFile> stage_grid(const Grid& grid, const std::string& path,
                                       GridEncoding encoding) {
  check_writable(grid, path);
  const std::string header = format_header(grid, encoding);
  // Never write a header our reader would refuse (a "curves" side without segments, a malformed
  // patch hash, ...): check it with the reader's own code.
  try {
    parse_header(header.substr(0, header.size() - 1), path);
  } catch (const Error& e) {
    throw Error(ErrorKind::Output, path, e.place(), "refusing to write: " + e.reason());
  }
  auto file = std::make_unique<AtomicFile>(path);
  std::ostream& os = file->stream();
  os.write(header.data(), std::streamsize(header.size()));
  for (const std::vector<double>* f : fields_of(grid)) {
    if (encoding == GridEncoding::text) {
      write_text_values(os, *f);
    } else if (kHostIsLittleEndian) {
      os.write(reinterpret_cast<const char*>(f->data()), std::streamsize(f->size() * 8));
    } else {
      std::vector<double> swapped = *f;
      byte_swap_doubles(swapped.data(), swapped.size());
      os.write(reinterpret_cast<const char*>(swapped.data()), std::streamsize(swapped.size() * 8));
    }
  }
  file->prepare();
  return file;
}

} // namespace sg::io
