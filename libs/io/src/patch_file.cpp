// The patch file (.nurbs.json): docs/formats.md "Patch file".
//
// Writing builds an nlohmann::ordered_json value (member order as documented), checks it with the
// same code the reader uses (so that we never write a file we would refuse to read), and prints
// it with arrays of numbers on one line. nlohmann prints doubles as the shortest decimal that
// reads back to the same bits (Grisu2 + strtod), which is what makes the round trip exact.
#include "surfgrid/io/patch.h"

#include "find_by_id.h"
#include "surfgrid/io/file_kind.h"

#include "json_support.h"

#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/core/sha256.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <set>
#include <thread>

namespace sg::io {
namespace {

using json_support::dump_one_line;
using json_support::Json;
using json_support::line_column;
using json_support::print;
using json_support::short_json_message;

constexpr const char* kFormatName = "surfgrid-nurbs";
constexpr int kVersion = 1;

// ---------------------------------------------------------------------------------------------
// Reading: every accessor takes the JSON pointer of the value so that errors name the place.

class Reader : public json_support::JsonReader {
public:
  using JsonReader::JsonReader;

  std::vector<Vec3> points(const Json& j, const std::string& place, long long count, int dims,
                           const std::string& count_rule) const {
    const std::vector<double> flat = numbers(j, place, count * dims, count_rule);
    std::vector<Vec3> out(static_cast<size_t>(count));
    for (long long k = 0; k < count; ++k) {
      out[k].x = flat[k * dims];
      out[k].y = flat[k * dims + 1];
      out[k].z = dims == 3 ? flat[k * dims + 2] : 0.0;
    }
    return out;
  }

  // nurbs::validate names the place but not the file: add it.
  template <class Shape> void validate_shape(const Shape& shape, const std::string& place) const {
    try {
      nurbs::validate(shape, place);
    } catch (const Error& e) {
      fail(e.place(), e.reason());
    }
  }

  nurbs::BSplineCurve curve(const Json& j, const std::string& place, int dims) const {
    nurbs::BSplineCurve c;
    c.degree = integer_at(j, "degree", place);
    if (c.degree < 1) fail(place + "/degree", "degree " + std::to_string(c.degree) + " < 1");
    c.periodic = boolean_at(j, "periodic", place);
    const Json& poles = array(member(j, "poles", place), place + "/poles");
    if (poles.size() % dims != 0)
      fail(place + "/poles", std::to_string(poles.size()) + " numbers, not a multiple of " +
                                 std::to_string(dims) + " (" + std::to_string(dims) + " per pole)");
    const long long n = (long long)(poles.size() / dims);
    c.poles = points(poles, place + "/poles", n, dims, "");
    c.knots = numbers(member(j, "knots", place), place + "/knots", n + c.degree + 1,
                      "poles + degree + 1");
    if (const Json* w = optional_member(j, "weights", place))
      c.weights = numbers(*w, place + "/weights", n, "one per pole");
    validate_shape(c, place);
    return c;
  }

  nurbs::BSplineSurface surface(const Json& j, const std::string& place) const {
    nurbs::BSplineSurface s;
    s.degree_u = integer_at(j, "degree_u", place);
    s.degree_v = integer_at(j, "degree_v", place);
    s.poles_u = integer_at(j, "poles_u", place);
    s.poles_v = integer_at(j, "poles_v", place);
    if (s.degree_u < 1) fail(place + "/degree_u", "degree " + std::to_string(s.degree_u) + " < 1");
    if (s.degree_v < 1) fail(place + "/degree_v", "degree " + std::to_string(s.degree_v) + " < 1");
    if (s.poles_u < 1) fail(place + "/poles_u", "pole count " + std::to_string(s.poles_u) + " < 1");
    if (s.poles_v < 1) fail(place + "/poles_v", "pole count " + std::to_string(s.poles_v) + " < 1");
    s.periodic_u = boolean_at(j, "periodic_u", place);
    s.periodic_v = boolean_at(j, "periodic_v", place);
    s.knots_u = numbers(member(j, "knots_u", place), place + "/knots_u",
                        (long long)s.poles_u + s.degree_u + 1, "poles_u + degree_u + 1");
    s.knots_v = numbers(member(j, "knots_v", place), place + "/knots_v",
                        (long long)s.poles_v + s.degree_v + 1, "poles_v + degree_v + 1");
    const long long n = (long long)s.poles_u * s.poles_v;
    s.poles = points(member(j, "poles", place), place + "/poles", n, 3,
                     "3 per pole, poles_u * poles_v poles");
    if (const Json* w = optional_member(j, "weights", place))
      s.weights = numbers(*w, place + "/weights", n, "one per pole, poles_u * poles_v");
    validate_shape(s, place);
    return s;
  }

  Edge edge(const Json& j, const std::string& place) const {
    Edge e;
    e.id = integer_at(j, "id", place);
    if (e.id < 1) fail(place + "/id", "edge id " + std::to_string(e.id) + " < 1");
    e.degenerate = boolean_at(j, "degenerate", place);
    e.tolerance = number_at(j, "tolerance", place);
    if (e.tolerance < 0) fail(place + "/tolerance", "negative tolerance");
    e.t_first = number_at(j, "t_first", place);
    e.t_last = number_at(j, "t_last", place);
    if (const Json* c = optional_member(j, "curve", place))
      e.curve = curve(*c, place + "/curve", 3);
    else if (!e.degenerate)
      fail(place, "missing member \"curve\" (only a degenerate edge may have no 3D curve)");
    return e;
  }

  EdgeUse edge_use(const Json& j, const std::string& place, const std::set<int>& edge_ids) const {
    EdgeUse use;
    use.edge_id = integer_at(j, "edge", place);
    if (!edge_ids.count(use.edge_id))
      fail(place + "/edge",
           "dangling edge id " + std::to_string(use.edge_id) + ": no such edge in /edges");
    use.t_first = number_at(j, "t_first", place);
    use.t_last = number_at(j, "t_last", place);
    use.reversed = boolean_at(j, "reversed", place);
    use.seam = boolean_at(j, "seam", place);
    use.pcurve = curve(member(j, "pcurve", place), place + "/pcurve", 2);
    return use;
  }

  Patch patch(const Json& j, const std::string& place, const std::set<int>& edge_ids) const {
    Patch p;
    p.id = integer_at(j, "id", place);
    if (p.id < 1) fail(place + "/id", "patch id " + std::to_string(p.id) + " < 1");
    p.name = string_at(j, "name", place, std::string());
    p.source_type = string_at(j, "source_type", place, std::string());
    p.reversed = boolean_at(j, "reversed", place, false);
    p.surface = surface(member(j, "surface", place), place + "/surface");
    const std::string dp = place + "/domain";
    const Json& d = member(j, "domain", place);
    p.u_min = number_at(d, "u_min", dp);
    p.u_max = number_at(d, "u_max", dp);
    p.v_min = number_at(d, "v_min", dp);
    p.v_max = number_at(d, "v_max", dp);
    if (!(p.u_min < p.u_max)) fail(dp, "empty domain: u_min >= u_max");
    if (!(p.v_min < p.v_max)) fail(dp, "empty domain: v_min >= v_max");
    if (const Json* loops = optional_member(j, "loops", place)) {
      const std::string lp = place + "/loops";
      array(*loops, lp);
      for (size_t k = 0; k < loops->size(); ++k) {
        const std::string here = lp + "/" + std::to_string(k);
        const Json& lj = (*loops)[k];
        Loop loop;
        loop.outer = boolean_at(lj, "outer", here);
        const Json& uses = array(member(lj, "edges", here), here + "/edges");
        if (uses.empty()) fail(here + "/edges", "a loop needs at least one edge use");
        for (size_t e = 0; e < uses.size(); ++e)
          loop.edges.push_back(edge_use(uses[e], here + "/edges/" + std::to_string(e), edge_ids));
        p.loops.push_back(std::move(loop));
      }
    }
    return p;
  }

  PatchFile file(const Json& root) const {
    expect_object(root, "");
    const std::string format = string(member(root, "format", ""), "/format");
    if (format != kFormatName)
      fail("/format", "format \"" + format + "\" is not \"" + kFormatName + "\"");
    const int version = integer(member(root, "version", ""), "/version");
    if (version != kVersion)
      fail("/version", "unsupported version " + std::to_string(version) + " (this reader reads " +
                           std::to_string(kVersion) + ")");
    PatchFile f;
    f.units = string_at(root, "units", "");
    if (f.units.empty()) fail("/units", "empty units");
    if (const Json* src = optional_member(root, "source", "")) {
      f.source_file = string_at(*src, "file", "/source", std::string());
      f.source_sha256 = string_at(*src, "sha256", "/source", std::string());
    }
    f.generator = string_at(root, "generator", "", std::string());
    std::set<int> edge_ids;
    if (const Json* edges = optional_member(root, "edges", "")) {
      array(*edges, "/edges");
      for (size_t k = 0; k < edges->size(); ++k) {
        const std::string here = "/edges/" + std::to_string(k);
        f.edges.push_back(edge((*edges)[k], here));
        if (!edge_ids.insert(f.edges.back().id).second)
          fail(here + "/id", "duplicate edge id " + std::to_string(f.edges.back().id));
      }
    }
    const Json& patches = array(member(root, "patches", ""), "/patches");
    std::set<int> patch_ids;
    for (size_t k = 0; k < patches.size(); ++k) {
      const std::string here = "/patches/" + std::to_string(k);
      f.patches.push_back(patch(patches[k], here, edge_ids));
      if (!patch_ids.insert(f.patches.back().id).second)
        fail(here + "/id", "duplicate patch id " + std::to_string(f.patches.back().id));
    }
    return f;
  }
};

// ---------------------------------------------------------------------------------------------
// Writing.

Json flat(const std::vector<double>& values) {
  Json a = Json::array();
  a.get_ref<Json::array_t&>().reserve(values.size());
  for (double d : values) a.push_back(d);
  return a;
}

Json curve_json(const nurbs::BSplineCurve& c, int dims, const std::string& place) {
  Json poles = Json::array();
  for (size_t k = 0; k < c.poles.size(); ++k) {
    const Vec3& p = c.poles[k];
    poles.push_back(p.x);
    poles.push_back(p.y);
    if (dims == 3) {
      poles.push_back(p.z);
    } else if (p.z != 0.0) {
      throw Error(ErrorKind::Output, "", place + "/poles/" + std::to_string(2 * k),
                  "refusing to write: pole " + std::to_string(k) + " of a 2D pcurve has z != 0");
    }
  }
  Json j;
  j["degree"] = c.degree;
  j["periodic"] = c.periodic;
  j["knots"] = flat(c.knots);
  j["poles"] = std::move(poles);
  if (!c.weights.empty()) j["weights"] = flat(c.weights);
  return j;
}

Json surface_json(const nurbs::BSplineSurface& s) {
  Json j;
  j["degree_u"] = s.degree_u;
  j["degree_v"] = s.degree_v;
  j["poles_u"] = s.poles_u;
  j["poles_v"] = s.poles_v;
  j["periodic_u"] = s.periodic_u;
  j["periodic_v"] = s.periodic_v;
  j["knots_u"] = flat(s.knots_u);
  j["knots_v"] = flat(s.knots_v);
  Json poles = Json::array();
  poles.get_ref<Json::array_t&>().reserve(3 * s.poles.size());
  for (const Vec3& p : s.poles) {
    poles.push_back(p.x);
    poles.push_back(p.y);
    poles.push_back(p.z);
  }
  j["poles"] = std::move(poles);
  if (!s.weights.empty()) j["weights"] = flat(s.weights);
  return j;
}

Json file_json(const PatchFile& f) {
  Json root;
  root["format"] = kFormatName;
  root["version"] = kVersion;
  root["units"] = f.units;
  root["source"] = {{"file", f.source_file}, {"sha256", f.source_sha256}};
  root["generator"] = f.generator;
  Json edges = Json::array();
  for (size_t k = 0; k < f.edges.size(); ++k) {
    const Edge& e = f.edges[k];
    Json j;
    j["id"] = e.id;
    j["degenerate"] = e.degenerate;
    j["tolerance"] = e.tolerance;
    j["t_first"] = e.t_first;
    j["t_last"] = e.t_last;
    if (e.curve) j["curve"] = curve_json(*e.curve, 3, "/edges/" + std::to_string(k) + "/curve");
    edges.push_back(std::move(j));
  }
  root["edges"] = std::move(edges);
  Json patches = Json::array();
  for (size_t pk = 0; pk < f.patches.size(); ++pk) {
    const Patch& p = f.patches[pk];
    Json j;
    j["id"] = p.id;
    j["name"] = p.name;
    j["source_type"] = p.source_type;
    j["reversed"] = p.reversed;
    j["domain"] = {{"u_min", p.u_min}, {"u_max", p.u_max}, {"v_min", p.v_min}, {"v_max", p.v_max}};
    j["surface"] = surface_json(p.surface);
    Json loops = Json::array();
    for (size_t lk = 0; lk < p.loops.size(); ++lk) {
      const Loop& l = p.loops[lk];
      Json uses = Json::array();
      for (size_t uk = 0; uk < l.edges.size(); ++uk) {
        const EdgeUse& u = l.edges[uk];
        Json uj;
        uj["edge"] = u.edge_id;
        uj["t_first"] = u.t_first;
        uj["t_last"] = u.t_last;
        uj["reversed"] = u.reversed;
        uj["seam"] = u.seam;
        uj["pcurve"] =
            curve_json(u.pcurve, 2,
                       "/patches/" + std::to_string(pk) + "/loops/" + std::to_string(lk) +
                           "/edges/" + std::to_string(uk) + "/pcurve");
        uses.push_back(std::move(uj));
      }
      loops.push_back({{"outer", l.outer}, {"edges", std::move(uses)}});
    }
    j["loops"] = std::move(loops);
    patches.push_back(std::move(j));
  }
  root["patches"] = std::move(patches);
  return root;
}

// ---------------------------------------------------------------------------------------------
// The canonical byte stream hashed by patch_hash (docs/formats.md "Patch hash").

class HashStream {
public:
  void u8(bool b) { bytes_.push_back(char(b ? 1 : 0)); }
  void i64(long long v) {
    const auto u = std::uint64_t(v);
    for (int k = 0; k < 8; ++k) bytes_.push_back(char((u >> (8 * k)) & 0xff));
  }
  void f64(double d) {
    std::uint64_t u;
    std::memcpy(&u, &d, 8);
    for (int k = 0; k < 8; ++k) bytes_.push_back(char((u >> (8 * k)) & 0xff));
  }
  void doubles(const std::vector<double>& v) {
    i64((long long)v.size());
    for (double d : v) f64(d);
  }
  void points(const std::vector<Vec3>& v, int dims) {
    i64((long long)v.size());
    for (const Vec3& p : v) {
      f64(p.x);
      f64(p.y);
      if (dims == 3) f64(p.z);
    }
  }
  void text(const char* s) { bytes_ += s; }
  const std::string& bytes() const { return bytes_; }

private:
  std::string bytes_;
};

} // namespace

const Patch* PatchFile::find_patch(int id) const {
  return find_by_id(patches, id);
}
const Edge* PatchFile::find_edge(int id) const {
  return find_by_id(edges, id);
}

PatchFile parse_patch_file(const std::string& text, const std::string& path_for_messages) {
  expect_file_kind(path_for_messages, text, FileKind::patch);
  const Json root = json_support::parse_document(text, path_for_messages);
  return Reader(path_for_messages).file(root);
}

PatchFile read_patch_file(const std::string& path) {
  return parse_patch_file(read_file_bytes(path), path);
}

std::string format_patch_file(const PatchFile& file) {
  const Json root = file_json(file);
  // Never write what we would refuse to read (NaN/Inf, bad knots, dangling edge ids, ...). The
  // check runs on a second thread while the text is printed (both only read `root`): it is
  // 40% of the formatting, and the printing the rest.
  std::exception_ptr refused;
  std::thread check([&] {
    try {
      Reader("").file(root);
    } catch (...) {
      refused = std::current_exception();
    }
  });
  std::string out;
  try {
    print(root, out, 0);
  } catch (...) {
    check.join();
    throw;
  }
  check.join();
  if (refused) {
    try {
      std::rethrow_exception(refused);
    } catch (const Error& e) {
      throw Error(ErrorKind::Output, "", e.place(), "refusing to write: " + e.reason());
    }
  }
  out += "\n";
  return out;
}

void write_patch_file(const PatchFile& file, const std::string& path) {
  std::string text;
  try {
    text = format_patch_file(file);
  } catch (const Error& e) {
    throw Error(e.kind(), path, e.place(), e.reason());
  }
  write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

std::string patch_hash(const Patch& patch) {
  HashStream h;
  h.text("surfgrid-patch-hash-1\n");
  const nurbs::BSplineSurface& s = patch.surface;
  h.i64(s.degree_u);
  h.i64(s.degree_v);
  h.i64(s.poles_u);
  h.i64(s.poles_v);
  h.u8(s.periodic_u);
  h.u8(s.periodic_v);
  h.doubles(s.knots_u);
  h.doubles(s.knots_v);
  h.points(s.poles, 3);
  h.doubles(s.weights);
  h.f64(patch.u_min);
  h.f64(patch.u_max);
  h.f64(patch.v_min);
  h.f64(patch.v_max);
  h.i64((long long)patch.loops.size());
  for (const Loop& l : patch.loops) {
    h.u8(l.outer);
    h.i64((long long)l.edges.size());
    for (const EdgeUse& u : l.edges) {
      h.i64(u.edge_id);
      h.f64(u.t_first);
      h.f64(u.t_last);
      h.u8(u.reversed);
      h.u8(u.seam);
      h.i64(u.pcurve.degree);
      h.u8(u.pcurve.periodic);
      h.doubles(u.pcurve.knots);
      h.points(u.pcurve.poles, 2);
      h.doubles(u.pcurve.weights);
    }
  }
  return sha256_hex(h.bytes());
}

} // namespace sg::io
