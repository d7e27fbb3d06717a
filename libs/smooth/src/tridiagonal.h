// Private to libs/smooth: the tridiagonal solves of the line relaxation (elliptic_level.cpp), two
// right-hand sides at once (the u and v corrections of a line), cyclic for a closed line.
#pragma once

#include <vector>

namespace sg::smooth::detail {

/// The system of one grid line and the work arrays of its solve (per thread, reused from line to
/// line). Row t: lower[t] x[t-1] + diag[t] x[t] + upper[t] x[t+1] = rhs[t].
struct LineSystem {
  std::vector<double> lower, diag, upper, rhs_u, rhs_v, w, z_u, z_v;
  std::vector<char> moves; // the node is active and regular: it takes part in the solve
  // Per row the squared (u,v) distance to the nearest of its edge neighbours off the line and
  // ahead of it on the line, as the assembly gathered them (the step bound, elliptic_level.cpp).
  std::vector<double> nearest2;
  // The couplings of the second and the last-but-one row to the line's ends, before the solve
  // drops those of rows that do not move (slide_line_ends reads them).
  double end_lower = 0, end_upper = 0;
  // Room for m rows, grown and never shrunk: the line relaxation sets every entry below m that it
  // reads (thomas writes w before reading it, cyclic_thomas fills z), so the arrays of a longer
  // line serve a shorter one as they are (line_sweep keeps one pair per thread for the run).
  void resize(int m) {
    if (int(diag.size()) >= m) return;
    for (auto* a : {&lower, &diag, &upper, &rhs_u, &rhs_v, &w, &z_u, &z_v, &nearest2})
      a->assign(m, 0.0);
    moves.assign(m, 0);
  }
};

/// Thomas algorithm for rows 0..m-1, two right-hand sides, in place (x_u, x_v hold the right-hand
/// sides and become the solution; w is scratch). lower[0] and upper[m-1] are ignored.
void thomas(int m, const std::vector<double>& lower, const std::vector<double>& diag,
            const std::vector<double>& upper, std::vector<double>& x_u, std::vector<double>& x_v,
            std::vector<double>& w);

/// thomas on two systems of m rows at once (a.rhs_u, a.rhs_v and b's solved in place; w scratch),
/// their recurrences interleaved: the same bits as thomas on each.
void thomas_pair(int m, LineSystem& a, LineSystem& b);

/// The same for a closed line: lower[0] couples row 0 to x[m-1] and upper[m-1] row m-1 to x[0]
/// (Sherman-Morrison, m >= 3). Solves for b.rhs_u, b.rhs_v in place; b.z_u, b.z_v, b.w scratch.
void cyclic_thomas(int m, LineSystem& b);

} // namespace sg::smooth::detail
