// Reads every GridConnectivity1to1_t of a CGNS file back through libcgns and checks it against
// the coordinates alone, as a solver would use it: each node of a PointRange, mapped by SIDS's
// Transform (donor = T (index - Begin) + DonorBegin), is a node of the donor at the same point,
// the range's end maps to DonorEnd, and a step into the zone maps to a step out of the donor.
#pragma once

#include <catch2/catch.hpp>
#include <cgnslib.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace sg::test {

struct CgnsZoneNodes {
  cgsize_t ni = 0, nj = 0;
  std::vector<double> x, y, z;
  std::array<double, 3> at(cgsize_t i, cgsize_t j) const { // 1-based
    const size_t k = size_t((i - 1) + ni * (j - 1));
    return {x[k], y[k], z[k]};
  }
  bool inside(cgsize_t i, cgsize_t j) const { return i >= 1 && i <= ni && j >= 1 && j <= nj; }
};

struct CgnsConnectivitySummary {
  int interfaces = 0, boundaries = 0;
  long long matched_nodes = 0, unmatched_nodes = 0;
  double max_gap = 0;
  std::string first_unmatched; // "zone Z interface I node (i,j): gap G", for the message
};

inline CgnsConnectivitySummary check_cgns_connectivity(const std::string& path) {
  int fn = -1;
  REQUIRE(cg_open(path.c_str(), CG_MODE_READ, &fn) == CG_OK);
  int nzones = 0;
  REQUIRE(cg_nzones(fn, 1, &nzones) == CG_OK);
  std::map<std::string, CgnsZoneNodes> zones;
  std::vector<std::string> names(size_t(nzones) + 1);
  for (int z = 1; z <= nzones; ++z) {
    char name[33];
    cgsize_t size[6];
    REQUIRE(cg_zone_read(fn, 1, z, name, size) == CG_OK);
    CgnsZoneNodes nodes;
    nodes.ni = size[0], nodes.nj = size[1];
    const size_t n = size_t(size[0] * size[1]);
    cgsize_t first[2] = {1, 1}, last[2] = {size[0], size[1]};
    for (auto [coordinate, values] :
         {std::pair{"CoordinateX", &nodes.x}, std::pair{"CoordinateY", &nodes.y},
          std::pair{"CoordinateZ", &nodes.z}}) {
      values->resize(n);
      REQUIRE(cg_coord_read(fn, 1, z, coordinate, CGNS_ENUMV(RealDouble), first, last,
                            values->data()) == CG_OK);
    }
    names[size_t(z)] = name;
    zones[name] = std::move(nodes);
  }
  CgnsConnectivitySummary summary;
  for (int z = 1; z <= nzones; ++z) {
    const CgnsZoneNodes& me = zones[names[size_t(z)]];
    int n1to1 = 0, nbocos = 0;
    REQUIRE(cg_n1to1(fn, 1, z, &n1to1) == CG_OK);
    REQUIRE(cg_nbocos(fn, 1, z, &nbocos) == CG_OK);
    summary.boundaries += nbocos;
    for (int c = 1; c <= n1to1; ++c) {
      char name[33], donor_name[33];
      cgsize_t range[4], donor_range[4];
      int t[2];
      REQUIRE(cg_1to1_read(fn, 1, z, c, name, donor_name, range, donor_range, t) == CG_OK);
      INFO("zone " << names[size_t(z)] << " interface " << name << " donor " << donor_name);
      REQUIRE(zones.count(donor_name) == 1);
      const CgnsZoneNodes& donor = zones[donor_name];
      ++summary.interfaces;
      const int ta[2] = {std::abs(t[0]) - 1, std::abs(t[1]) - 1};
      REQUIRE(ta[0] != ta[1]);
      auto map = [&](cgsize_t i, cgsize_t j) {
        const cgsize_t d[2] = {i - range[0], j - range[1]};
        std::array<cgsize_t, 2> out = {donor_range[0], donor_range[1]};
        for (int a = 0; a < 2; ++a) out[size_t(ta[a])] += (t[a] > 0 ? 1 : -1) * d[a];
        return out;
      };
      const cgsize_t di = range[2] > range[0] ? 1 : 0, dj = range[3] > range[1] ? 1 : 0;
      REQUIRE(di + dj == 1); // a range along one side
      const cgsize_t count = (range[2] - range[0]) + (range[3] - range[1]);
      for (cgsize_t k = 0; k <= count; ++k) {
        const cgsize_t i = range[0] + k * di, j = range[1] + k * dj;
        const auto d = map(i, j);
        REQUIRE(donor.inside(d[0], d[1]));
        const auto p = me.at(i, j), q = donor.at(d[0], d[1]);
        double gap = 0;
        for (int a = 0; a < 3; ++a) gap = std::max(gap, std::abs(p[size_t(a)] - q[size_t(a)]));
        summary.max_gap = std::max(summary.max_gap, gap);
        if (gap == 0)
          ++summary.matched_nodes;
        else if (summary.unmatched_nodes++ == 0)
          summary.first_unmatched = "zone " + names[size_t(z)] + " interface " + name + " node (" +
                                    std::to_string(i) + "," + std::to_string(j) + "): gap " +
                                    std::to_string(gap);
      }
      const auto end = map(range[2], range[3]);
      CHECK(end[0] == donor_range[2]);
      CHECK(end[1] == donor_range[3]);
      // A step into this zone across the interface is a step out of the donor.
      const cgsize_t inward_i = di ? 0 : (range[0] == 1 ? 1 : -1);
      const cgsize_t inward_j = dj ? 0 : (range[1] == 1 ? 1 : -1);
      const auto beyond = map(range[0] + inward_i, range[1] + inward_j);
      CHECK_FALSE(donor.inside(beyond[0], beyond[1]));
    }
  }
  cg_close(fn);
  return summary;
}

} // namespace sg::test
