#pragma once
/// @file task_context.hpp
/// What a task sees of one tick, written without compile-time sizes: the layout of the decision
/// vector ξ, the tick's model quantities and references, as plain pointers into the controller's
/// fixed-size storage. Tasks are written once against this view (Eigen::Map / Ref, nothing
/// allocates), so the many compile-time sizes of a controller (one HQP per contact mode) do not
/// each instantiate their own copy of the task code: compile time stays linear in the number of
/// modes with a small constant.
///
/// ξ = [v̇ at the variable DoFs vsel (nvd); λ_l (nc); λ_c (pyramid coefficients of the closed
/// contacts, contact by contact)]. The generalized force balance is affine in ξ,
///   e(ξ) = H v̇ + C + g − J_lᵀ λ_l − Σ_c J_cᵀ W_c λ_c = E ξ + (C + g),
/// with E (nv × nx, column-major) built by the mode problem before the tasks are filled.
#include <Eigen/Core>

#include "spwbc/spatial.hpp"
#include "spwbc/wbc/references.hpp"

namespace spwbc::wbc {

using MatRef = Eigen::Ref<Eigen::MatrixXd>;
using VecRef = Eigen::Ref<Eigen::VectorXd>;
using CMatMap = Eigen::Map<const Eigen::MatrixXd>;
using CVecMap = Eigen::Map<const Eigen::VectorXd>;

struct TaskContext {
  // --- layout of ξ and of the problem's tree (problem tree: the serial one for DMC)
  int nv = 0, nq = 0, nvd = 0, nx = 0, nc = 0, na = 0, np = 0, ncontacts = 0;
  int ix_ll = 0, ix_lc = 0;        ///< first column of λ_l, λ_c
  bool loop_accel = false;         ///< FD: the loop-acceleration rows (eq. 6) are in level 0
  const int* vsel = nullptr;       ///< nvd: DoF of each acceleration variable
  const int* v_to_x = nullptr;     ///< nv: variable of each DoF, -1 if none (RD: parallel DoFs)
  const int* base_v = nullptr;     ///< 6
  const int* actuated_v = nullptr; ///< na
  const int* passive_v = nullptr;  ///< np
  /// RD: the npp passive parallel DoFs (no acceleration variable) and the basis of the rows of
  /// eq. 14 kept there (wbc/loop_reachable_rows.hpp): the first rpp rows of Bpp (npp × npp,
  /// column-major). npp = 0 in FD and DMC (every passive row is kept as it is).
  int npp = 0, rpp = 0;
  const int* passive_parallel_v = nullptr;
  const Scalar* Bpp = nullptr;
  const int* idx_q = nullptr;      ///< per problem body: first q index
  const int* idx_v = nullptr;      ///< per problem body: first v index
  const int* body_map = nullptr;   ///< description (full) body -> problem body, -1 if removed
  // --- contacts (per contact of the description)
  const bool* contact_active = nullptr;
  const int* contact_col = nullptr;    ///< first λ_c column, -1 if open
  const int* contact_nvert = nullptr;
  const int* contact_dim = nullptr;    ///< 6 polygon, 3 point
  const int* contact_frame = nullptr;
  // --- the tick
  const Scalar* q = nullptr;
  const Scalar* v = nullptr;
  const Scalar* E = nullptr;          ///< nv × nx
  const Scalar* nle = nullptr;        ///< nv
  const Scalar* Jl = nullptr;         ///< nc × nv
  const Scalar* gamma = nullptr;      ///< nc
  const Scalar* tau_lo = nullptr;     ///< na actuator limits of the problem tree
  const Scalar* tau_hi = nullptr;
  const SE3* frame = nullptr;         ///< per frame id
  const Motion* twist = nullptr;
  const Motion* dJv = nullptr;
  const Scalar* J = nullptr;          ///< frame f: 6 × nv at J + 6 nv f
  const Scalar* W = nullptr;          ///< contact c: 6 × kMaxContactCoefficients at W + 6 · that · c
  int w_stride = 0;                   ///< doubles per contact wrench map
  const Vector3* com = nullptr;
  const Vector3* com_vel = nullptr;
  const Vector3* com_dJv = nullptr;
  const Scalar* Jcom = nullptr;       ///< 3 × nv
  // --- references
  const FrameReference* frame_ref = nullptr;
  const Force* wrench_ref = nullptr;
  const Scalar* q_ref = nullptr;      ///< full-tree posture reference
  const Scalar* v_ref = nullptr;
  const FrameReference* com_ref = nullptr;
  const int* full_idx_q = nullptr;    ///< per description body (posture references are full-tree)
  const int* full_idx_v = nullptr;

  CMatMap Emat() const { return CMatMap(E, nv, nx); }
  CVecMap nleVec() const { return CVecMap(nle, nv); }
  CMatMap frameJ(int f) const { return CMatMap(J + std::ptrdiff_t(6) * nv * f, 6, nv); }
  CMatMap wrenchMap(int c) const { return CMatMap(W + std::ptrdiff_t(w_stride) * c, 6, 4 * contact_nvert[c]); }
  CMatMap loopJ() const { return CMatMap(Jl, nc, nv); }
  CMatMap comJ() const { return CMatMap(Jcom, 3, nv); }

  /// Rows J.row(rows[i]) restricted to the acceleration variables (columns 0..nvd-1 of ξ), times w,
  /// into A rows r.. (the rest of A's row is left as it is).
  template <class JT>
  void selectedColumns(const JT& Jsrc, int first_row, int nrows, Scalar w, MatRef A, int r) const {
    for (int j = 0; j < nvd; ++j)
      for (int i = 0; i < nrows; ++i) A(r + i, j) = w * Jsrc(first_row + i, vsel[j]);
  }
};

}  // namespace spwbc::wbc
