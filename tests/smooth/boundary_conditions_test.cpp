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
  CHECK_THROWS_AS(parse_boundary_conditions("imin=sliding"), sg::Error);
  CHECK_THROWS_AS(parse_boundary_conditions("imin=dirichlet-orthogonal:"), sg::Error);
  CHECK_THROWS_AS(parse_boundary_conditions("imin=dirichlet-orthogonal:-1"), sg::Error);
  CHECK_THROWS_AS(parse_boundary_conditions("imin=dirichlet-orthogonal:0.1x"), sg::Error);
  CHECK_THROWS_AS(parse_boundary_conditions("imin"), sg::Error);
}
