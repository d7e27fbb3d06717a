#include "surfgrid/core/error.h"
#include "surfgrid/smooth/boundary_conditions.h"

#include <catch2/catch.hpp>

using namespace sg::smooth;

TEST_CASE("parse_boundary_conditions: sides, all, spacing, errors", "[smooth]") {
  const BoundaryConditions bc =
      parse_boundary_conditions("all=orthogonal,imin=dirichlet,jmax=dirichlet-orthogonal:0.01");
  CHECK(bc[0].condition == SideCondition::dirichlet);
  CHECK(bc[1].condition == SideCondition::orthogonal);
  CHECK(bc[2].condition == SideCondition::orthogonal);
  CHECK(bc[3].condition == SideCondition::dirichlet_orthogonal);
  CHECK(bc[3].spacing == 0.01);
  CHECK_THROWS_AS(parse_boundary_conditions("imid=dirichlet"), sg::Error);
  CHECK_THROWS_WITH(parse_boundary_conditions("shared=floating"),
                    Catch::Contains("shared with another block are held"));
  std::string text = "all=orthogonal,shared=floating,imin=dirichlet";
  CHECK(take_shared_floating(text));
  CHECK(text == "all=orthogonal,imin=dirichlet");
  CHECK_FALSE(take_shared_floating(text));
  CHECK(text == "all=orthogonal,imin=dirichlet");
  CHECK_THROWS_WITH(parse_boundary_conditions("shared=orthogonal"),
                    Catch::Contains("shared=floating and --blocks"));
  CHECK_THROWS_AS(parse_boundary_conditions("imin=sliding"), sg::Error);
  CHECK_THROWS_AS(parse_boundary_conditions("imin=dirichlet-orthogonal:"), sg::Error);
  CHECK_THROWS_AS(parse_boundary_conditions("imin=dirichlet-orthogonal:-1"), sg::Error);
  CHECK_THROWS_AS(parse_boundary_conditions("imin=dirichlet-orthogonal:0.1x"), sg::Error);
  CHECK_THROWS_AS(parse_boundary_conditions("imin"), sg::Error);
}

TEST_CASE("shared sides: held whatever --bc says, their nodes kept to the bit", "[smooth]") {
  sg::io::Grid g;
  g.resize(4, 3);
  for (size_t k = 0; k < g.node_count(); ++k)
    g.u[k] = g.v[k] = g.x[k] = g.y[k] = g.z[k] = 0.1 * double(k) + 1.0 / 3.0;
  g.sides[size_t(sg::io::Side::jmin)].shared = {{0, 3}}; // all of jmin
  g.sides[size_t(sg::io::Side::imax)].shared = {{1, 2}}; // part of imax
  auto bc = sg::smooth::parse_boundary_conditions("all=orthogonal,imin=dirichlet-orthogonal:0.1");
  const auto held = sg::smooth::hold_shared_sides(g, bc);
  REQUIRE(held.size() == 2);
  CHECK(bc[size_t(sg::io::Side::jmin)].condition == sg::smooth::SideCondition::dirichlet);
  CHECK(bc[size_t(sg::io::Side::imax)].condition == sg::smooth::SideCondition::dirichlet);
  CHECK(bc[size_t(sg::io::Side::jmax)].condition == sg::smooth::SideCondition::orthogonal);
  CHECK(bc[size_t(sg::io::Side::imin)].condition ==
        sg::smooth::SideCondition::dirichlet_orthogonal);

  sg::io::Grid out = g;
  for (size_t k = 0; k < out.node_count(); ++k) out.x[k] += 1e-9, out.u[k] += 1e-9;
  sg::smooth::keep_shared_nodes(g, out);
  for (int i = 0; i < 4; ++i) CHECK(out.x[size_t(g.index(i, 0))] == g.x[size_t(g.index(i, 0))]);
  CHECK(out.u[size_t(g.index(3, 1))] == g.u[size_t(g.index(3, 1))]);
  CHECK(out.x[size_t(g.index(3, 2))] == g.x[size_t(g.index(3, 2))]);
  CHECK(out.x[size_t(g.index(1, 1))] != g.x[size_t(g.index(1, 1))]); // interior: the solver's
  CHECK(out.x[size_t(g.index(0, 2))] != g.x[size_t(g.index(0, 2))]); // jmax is not shared
}
