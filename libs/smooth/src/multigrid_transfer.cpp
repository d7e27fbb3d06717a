// The transfers between multigrid levels (see multigrid_transfer.h).
#include "multigrid_transfer.h"

#include "node_kernel.h"

#include <algorithm>

namespace sg::smooth::detail {

bool can_coarsen(const Level& fine) {
  return (fine.ni - 1) % 2 == 0 && (fine.nj - 1) % 2 == 0 && (fine.ni - 1) / 2 + 1 >= 5 &&
         (fine.nj - 1) / 2 + 1 >= 5;
}

Level coarsen_structure(const Level& fine) {
  Level c;
  c.ni = (fine.ni - 1) / 2 + 1;
  c.nj = (fine.nj - 1) / 2 + 1;
  c.periodic_i = fine.periodic_i, c.periodic_j = fine.periodic_j;
  c.off_i_u = fine.off_i_u, c.off_i_v = fine.off_i_v;
  c.off_j_u = fine.off_j_u, c.off_j_v = fine.off_j_v;
  const int n = c.ni * c.nj;
  c.u.resize(n), c.v.resize(n), c.f_u.assign(n, 0.0), c.f_v.assign(n, 0.0);
  c.p.resize(n), c.q.resize(n), c.role.resize(n), c.metric.resize(n);
  for (int j = 0; j < c.nj; ++j)
    for (int i = 0; i < c.ni; ++i) {
      const int k = c.index(i, j), kf = fine.index(2 * i, 2 * j);
      c.role[k] = fine.role[kf];
      // P, Q are per index step: one coarse step is two fine steps.
      c.p[k] = 2.0 * fine.p[kf];
      c.q[k] = 2.0 * fine.q[kf];
    }
  inject(fine, c, 1);
  return c;
}

void inject(const Level& fine, Level& coarse, int threads) {
  for_chunks(coarse.nj, threads, [&](int jb, int je) {
    for (int j = jb; j < je; ++j)
      for (int i = 0; i < coarse.ni; ++i) {
        const int k = coarse.index(i, j), kf = fine.index(2 * i, 2 * j);
        coarse.u[k] = fine.u[kf];
        coarse.v[k] = fine.v[kf];
        coarse.metric[k] = fine.metric[kf];
      }
  });
}

void restrict_full_weighting(const Level& fine, const std::vector<double>& r, const Level& coarse,
                             std::vector<double>& out, int threads) {
  out.resize(coarse.ni * coarse.nj);
  auto at = [&](int i, int j) {
    if (fine.periodic_i) i = (i + fine.ni - 1) % (fine.ni - 1);
    if (fine.periodic_j) j = (j + fine.nj - 1) % (fine.nj - 1);
    i = std::min(std::max(i, 0), fine.ni - 1);
    j = std::min(std::max(j, 0), fine.nj - 1);
    return r[fine.index(i, j)];
  };
  for_chunks(coarse.nj, threads, [&](int Jb, int Je) {
    for (int J = Jb; J < Je; ++J)
      for (int I = 0; I < coarse.ni; ++I) {
        const int k = coarse.index(I, J);
        if (coarse.role[k] != active) {
          out[k] = 0.0;
          continue;
        }
        const int i = 2 * I, j = 2 * J;
        out[k] =
            (4.0 * at(i, j) + 2.0 * (at(i - 1, j) + at(i + 1, j) + at(i, j - 1) + at(i, j + 1)) +
             at(i - 1, j - 1) + at(i + 1, j - 1) + at(i - 1, j + 1) + at(i + 1, j + 1)) /
            16.0;
      }
  });
  if (coarse.periodic_i)
    for (int J = 0; J < coarse.nj; ++J)
      out[coarse.index(coarse.ni - 1, J)] = out[coarse.index(0, J)];
  if (coarse.periodic_j)
    for (int I = 0; I < coarse.ni; ++I)
      out[coarse.index(I, coarse.nj - 1)] = out[coarse.index(I, 0)];
}

void prolong_add(const Level& coarse, const std::vector<double>& e_u,
                 const std::vector<double>& e_v, Level& fine, const SweepSettings& st) {
  // By rows: a row writes its own nodes and their mirrors only (row 0 the mirror row's).
  for_chunks(fine.last_row() + 1, st.threads, [&](int jb, int je) {
    for (int j = jb; j < je; ++j)
      for (int i = 0; i <= fine.last_column(); ++i) {
        const int k = fine.index(i, j);
        if (fine.role[k] != active) continue;
        const int I = i / 2, J = j / 2, di = i % 2, dj = j % 2;
        auto e = [&](const std::vector<double>& a) {
          const double c00 = a[coarse.index(I, J)];
          const double c10 = di ? a[coarse.index(I + 1, J)] : c00;
          const double c01 = dj ? a[coarse.index(I, J + 1)] : c00;
          const double c11 = di && dj ? a[coarse.index(I + 1, J + 1)] : (di ? c10 : c01);
          return 0.25 * (c00 + c10 + c01 + c11);
        };
        DoubleDouble u_new = fine.u[k] + e(e_u), v_new = fine.v[k] + e(e_v);
        if (!finite(u_new) || !finite(v_new)) continue;
        u_new = step_within(fine.u[k], u_new, st.u_min, st.u_max);
        v_new = step_within(fine.v[k], v_new, st.v_min, st.v_max);
        fine.set(i, j, u_new, v_new);
      }
  });
}

} // namespace sg::smooth::detail
