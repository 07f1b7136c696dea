#pragma once
/// @file loop_reachable_rows.hpp
/// Which rows of eq. 14 RD-WBC keeps at the parallel joints.
///
/// RD drops the parallel joints' accelerations (v̇_p ≡ 0, Sec. IV-C). Eq. 14 at the passive
/// parallel DoFs P then reads
///   Π_P (H_{·,bs} v̇_bs + C + g − J_lᵀ λ_l − J_cᵀ λ_c) = 0.
/// Along a direction n of those DoFs that the loop closures do not see, J_{l,P} n = 0 (a rod
/// spinning about its own axis between two ball joints), no loop force enters: the row is
/// nᵀ(H_{P,bs} v̇_bs + C_P + g_P) = 0, a statement about the parallel bodies' own (tiny) inertia,
/// which the robot satisfies with the very acceleration RD leaves out. Kept, it would constrain the
/// serial accelerations: the HQP's rank test is relative to a row's norm, so however small the rod's
/// inertia, such a row removes one DoF of the serial chain from every lower priority (in single
/// support: one DoF of the swing leg, which then cannot follow its trajectory). RD therefore keeps
/// eq. 14 at the parallel DoFs only on range(J_{l,P}ᵀ), the directions the loop forces balance:
///   Bᵀ Π_P e(ξ) = 0,  B (|P| × r) an orthonormal basis of range(J_{l,P}ᵀ), r = rank J_{l,P}.
/// (FD keeps every row: its parallel accelerations are variables and satisfy them.)
#include <cmath>

#include "spwbc/spatial.hpp"

namespace spwbc::wbc::detail {

/// Orthonormal basis of range(J_{l,P}ᵀ) by Gram-Schmidt with re-orthogonalisation over the rows
/// of J_l restricted to the n DoFs `dofs` (J_l: nc rows, column-major). Writes the basis vectors
/// as the first r rows of B (n × n, column-major; the other rows are zero) and returns r. A row
/// whose component outside the basis so far is below tol × its norm adds nothing (the HQP's
/// relative rank test, qp/hqp.hpp, uses the same kind of tolerance). Size-independent, no heap.
SPWBC_NOINLINE inline int loopReachableBasis(const Scalar* Jl, int nc, const int* dofs, int n, Scalar* B,
                                             Scalar tol = 1e-9) {
  for (int i = 0; i < n * n; ++i) B[i] = 0.0;
  auto b = [&](int i, int k) -> Scalar& { return B[i + std::ptrdiff_t(k) * n]; };
  int r = 0;
  for (int j = 0; j < nc && r < n; ++j) {
    Scalar norm0 = 0;
    for (int k = 0; k < n; ++k) {
      b(r, k) = Jl[j + std::ptrdiff_t(dofs[k]) * nc];
      norm0 += b(r, k) * b(r, k);
    }
    norm0 = std::sqrt(norm0);
    if (!(norm0 > 0)) continue;
    for (int pass = 0; pass < 2; ++pass) {  // classical Gram-Schmidt twice ("twice is enough")
      for (int i = 0; i < r; ++i) {
        Scalar d = 0;
        for (int k = 0; k < n; ++k) d += b(i, k) * b(r, k);
        for (int k = 0; k < n; ++k) b(r, k) -= d * b(i, k);
      }
    }
    Scalar norm = 0;
    for (int k = 0; k < n; ++k) norm += b(r, k) * b(r, k);
    norm = std::sqrt(norm);
    if (norm > tol * norm0) {
      for (int k = 0; k < n; ++k) b(r, k) /= norm;
      ++r;
    } else {
      for (int k = 0; k < n; ++k) b(r, k) = 0;
    }
  }
  return r;
}

}  // namespace spwbc::wbc::detail
