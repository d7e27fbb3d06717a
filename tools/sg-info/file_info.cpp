#include "file_info.h"

#include "surfgrid/io/file_kind.h"

#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/io/grid.h"
#include "surfgrid/io/patch.h"
#include "surfgrid/nurbs/bspline.h"

#include <algorithm>
#include <cstdio>
#include <set>

namespace sg::info {
namespace {

using Json = nlohmann::ordered_json;

FileKind kind_of(const std::string& bytes, const std::string& path) {
  const io::FileKind kind = io::sniff_file_kind(bytes.substr(0, 4096));
  if (kind == io::FileKind::grid) return FileKind::grid;
  if (kind == io::FileKind::patch || kind == io::FileKind::other_json) return FileKind::patch;
  throw_bad_input(path, "",
                  std::string("is ") + io::describe(kind) +
                      ", where a patch file (.nurbs.json) or a grid file (.sgrid) is expected");
}

Json patch_info(const io::Patch& p, const io::PatchFile& file) {
  Json j;
  j["id"] = p.id;
  j["name"] = p.name;
  j["source_type"] = p.source_type;
  j["degree_u"] = p.surface.degree_u;
  j["degree_v"] = p.surface.degree_v;
  j["poles_u"] = p.surface.poles_u;
  j["poles_v"] = p.surface.poles_v;
  // The weights decide, not the presence of a weights array (all-equal weights are polynomial).
  j["rational"] = nurbs::rational_weights_differ(p.surface.weights);
  j["periodic_u"] = p.surface.periodic_u;
  j["periodic_v"] = p.surface.periodic_v;
  j["domain"] = {{"u_min", p.u_min}, {"u_max", p.u_max}, {"v_min", p.v_min}, {"v_max", p.v_max}};
  j["reversed"] = p.reversed;
  std::set<int> edges, seams, degenerate;
  int uses = 0, holes = 0;
  Json loops = Json::array();
  for (const io::Loop& l : p.loops) {
    if (!l.outer) ++holes;
    Json lj;
    lj["outer"] = l.outer;
    Json ids = Json::array(), marks = Json::array();
    for (const io::EdgeUse& u : l.edges) {
      ++uses;
      edges.insert(u.edge_id);
      const io::Edge* e = file.find_edge(u.edge_id);
      const bool is_degenerate = e && e->degenerate;
      if (u.seam) seams.insert(u.edge_id);
      if (is_degenerate) degenerate.insert(u.edge_id);
      ids.push_back(u.edge_id);
      marks.push_back(u.seam ? "seam" : is_degenerate ? "degenerate" : "");
    }
    lj["edge_ids"] = std::move(ids);
    lj["edge_marks"] = std::move(marks);
    loops.push_back(std::move(lj));
  }
  j["loop_count"] = p.loops.size();
  j["hole_count"] = holes;
  j["edge_use_count"] = uses;
  j["edge_count"] = edges.size();
  j["seam_edge_count"] = seams.size();
  j["degenerate_edge_count"] = degenerate.size();
  j["loops"] = std::move(loops);
  j["hash"] = io::patch_hash(p);
  return j;
}

Json patch_file_info(const std::string& path, const std::string& bytes) {
  const io::PatchFile f = io::parse_patch_file(bytes, path);
  Json j;
  j["file"] = path;
  j["kind"] = "patch";
  j["format"] = "surfgrid-nurbs";
  j["version"] = 1;
  j["units"] = f.units;
  j["source_file"] = f.source_file;
  j["source_sha256"] = f.source_sha256;
  j["generator"] = f.generator;
  j["edge_count"] = f.edges.size();
  j["patch_count"] = f.patches.size();
  Json patches = Json::array();
  for (const io::Patch& p : f.patches) patches.push_back(patch_info(p, f));
  j["patches"] = std::move(patches);
  return j;
}

Json grid_info(const std::string& path, const std::string& bytes) {
  const io::Grid g = io::parse_grid(bytes, path);
  const std::string header_line = bytes.substr(0, bytes.find('\n'));
  Json j;
  j["file"] = path;
  j["kind"] = "grid";
  j["format"] = "surfgrid-grid";
  j["version"] = 1;
  // read_grid accepted the header, so it parses and names an encoding.
  j["encoding"] = Json::parse(header_line).at("encoding");
  j["ni"] = g.ni;
  j["nj"] = g.nj;
  j["node_count"] = g.node_count();
  j["patch"] = {{"id", g.patch_id}, {"hash", g.patch_hash}};
  j["periodic_i"] = g.periodic_i;
  j["periodic_j"] = g.periodic_j;
  j["units"] = g.units;
  Json range;
  const std::pair<const char*, const std::vector<double>*> fields[] = {
      {"u", &g.u}, {"v", &g.v}, {"x", &g.x}, {"y", &g.y}, {"z", &g.z}};
  for (const auto& [name, values] : fields) {
    const auto [lo, hi] = std::minmax_element(values->begin(), values->end());
    range[name] = {*lo, *hi};
  }
  j["range"] = std::move(range);
  const char* kind_names[5] = {"polyline", "line", "curves", "degenerate", "periodic"};
  Json sides;
  for (int s = 0; s < 4; ++s)
    sides[sg::io::side_name(sg::io::Side(s))] = {{"kind", kind_names[int(g.sides[s].kind)]},
                                                 {"segment_count", g.sides[s].segments.size()}};
  j["sides"] = std::move(sides);
  return j;
}

std::string num(const Json& j) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", j.get<double>());
  return buffer;
}

std::string periodicity(bool a, bool b, const char* da, const char* db) {
  if (a && b) return std::string("periodic in ") + da + " and " + db;
  if (a) return std::string("periodic in ") + da;
  if (b) return std::string("periodic in ") + db;
  return "not periodic";
}

std::string plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

} // namespace

FileKind detect_file_kind(const std::string& path) {
  return kind_of(read_file_bytes(path), path);
}

Json file_info(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  return kind_of(bytes, path) == FileKind::grid ? grid_info(path, bytes)
                                                : patch_file_info(path, bytes);
}

std::string file_info_text(const Json& j) {
  std::string out;
  auto line = [&](int indent, const std::string& text) {
    out += std::string(size_t(indent), ' ') + text + "\n";
  };
  const std::string file = j["file"].get<std::string>();
  if (j["kind"] == "grid") {
    line(0, file + ": grid file (surfgrid-grid v1, " + j["encoding"].get<std::string>() + "), " +
                std::to_string(j["ni"].get<int>()) + " x " + std::to_string(j["nj"].get<int>()) +
                " = " + std::to_string(j["node_count"].get<size_t>()) + " nodes, units " +
                j["units"].get<std::string>());
    const int patch = j["patch"]["id"].get<int>();
    line(2, patch == 0 ? std::string("patch: none")
                       : "patch " + std::to_string(patch) + ", hash " +
                             j["patch"]["hash"].get<std::string>());
    line(2, periodicity(j["periodic_i"].get<bool>(), j["periodic_j"].get<bool>(), "i", "j"));
    std::string ranges;
    for (const char* f : {"u", "v", "x", "y", "z"}) {
      if (!ranges.empty()) ranges += "  ";
      ranges += std::string(f) + " [" + num(j["range"][f][0]) + ", " + num(j["range"][f][1]) + "]";
    }
    line(2, "range: " + ranges);
    std::string sides;
    for (const auto& [name, side] : j["sides"].items()) {
      if (!sides.empty()) sides += ", ";
      sides += name + " " + side["kind"].get<std::string>();
      const size_t n = side["segment_count"].get<size_t>();
      if (n) sides += " (" + plural(n, "segment", "segments") + ")";
    }
    line(2, "sides: " + sides);
    return out;
  }
  line(0, file + ": patch file (surfgrid-nurbs v1), units " + j["units"].get<std::string>() + ", " +
              plural(j["patch_count"].get<size_t>(), "patch", "patches") + ", " +
              plural(j["edge_count"].get<size_t>(), "edge", "edges"));
  const std::string source = j["source_file"].get<std::string>();
  const std::string generator = j["generator"].get<std::string>();
  if (!source.empty() || !generator.empty())
    line(2, "source: " + (source.empty() ? std::string("-") : source) +
                (j["source_sha256"].get<std::string>().empty()
                     ? std::string()
                     : " (sha256 " + j["source_sha256"].get<std::string>() + ")") +
                ", generator: " + (generator.empty() ? std::string("-") : generator));
  for (const Json& p : j["patches"]) {
    std::string head = "patch " + std::to_string(p["id"].get<int>());
    if (!p["name"].get<std::string>().empty()) head += " \"" + p["name"].get<std::string>() + "\"";
    if (!p["source_type"].get<std::string>().empty())
      head += " (" + p["source_type"].get<std::string>() + ")";
    line(2, head);
    line(4, "degrees " + std::to_string(p["degree_u"].get<int>()) + " x " +
                std::to_string(p["degree_v"].get<int>()) + ", poles " +
                std::to_string(p["poles_u"].get<int>()) + " x " +
                std::to_string(p["poles_v"].get<int>()) + ", " +
                (p["rational"].get<bool>() ? "rational" : "non-rational") + ", " +
                periodicity(p["periodic_u"].get<bool>(), p["periodic_v"].get<bool>(), "u", "v"));
    const Json& d = p["domain"];
    line(4, "domain u [" + num(d["u_min"]) + ", " + num(d["u_max"]) + "] v [" + num(d["v_min"]) +
                ", " + num(d["v_max"]) + "]" + (p["reversed"].get<bool>() ? ", reversed" : ""));
    const size_t loops = p["loop_count"].get<size_t>();
    if (loops == 0) {
      line(4, "untrimmed (no boundary loops)");
    } else {
      const size_t holes = p["hole_count"].get<size_t>();
      line(4, plural(loops, "loop", "loops") + " (" + std::to_string(loops - holes) + " outer, " +
                  plural(holes, "hole", "holes") + "), " +
                  plural(p["edge_use_count"].get<size_t>(), "edge use", "edge uses") + " of " +
                  plural(p["edge_count"].get<size_t>(), "edge", "edges") + ": " +
                  std::to_string(p["seam_edge_count"].get<size_t>()) + " seam, " +
                  std::to_string(p["degenerate_edge_count"].get<size_t>()) + " degenerate");
      size_t k = 0;
      for (const Json& l : p["loops"]) {
        std::string uses;
        for (size_t e = 0; e < l["edge_ids"].size(); ++e) {
          if (!uses.empty()) uses += ", ";
          uses += std::to_string(l["edge_ids"][e].get<int>());
          const std::string mark = l["edge_marks"][e].get<std::string>();
          if (!mark.empty()) uses += " " + mark;
        }
        line(6, "loop " + std::to_string(k++) + (l["outer"].get<bool>() ? " outer" : " hole") +
                    ": edges " + uses);
      }
    }
    line(4, "hash " + p["hash"].get<std::string>());
  }
  return out;
}

} // namespace sg::info
