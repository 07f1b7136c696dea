#pragma once
/// @file solvers.hpp
/// Closed-loop kinematics solvers (Sec. II-C): position (eq. 7), velocity (eq. 8) and acceleration
/// (objective from eq. 6), forward and inverse.
///
///   forward  (state estimation): unknowns LS::forward_v = passive DoFs in the loops, given the
///            actuated ones (motors) and everything else.
///   inverse  (SPIK, Fig. 5):     unknowns LS::inverse_v = parallel DoFs in the loops (motors and
///            rods), given the serial ones (e.g. ankle pitch/roll targets).
///
/// Every solve is a box-constrained minimum-norm least-squares problem
///     min ‖A x - b‖  s.t.  lo ≤ x ≤ hi,   A = J_l restricted to the unknown columns,
/// solved by clamp-and-re-solve on the bounds, each pass by x = A_Fᵀ (A_F A_Fᵀ)⁺ r with a
/// diagonally pivoted (rank-revealing) Cholesky of the NC×NC Gram matrix. The minimum norm picks
/// the redundant motions (a rod's spin about its own axis) at zero. Positions iterate Newton steps
/// q ← q ⊕ δ (eq. 7) until ‖φ‖∞ ≤ tolerance, with a cap on iterations and on the step size.
///
/// Per-solve roles (LoopKnowns): a forward solve may hold some passive loop DoFs at their values in
/// q / v / a because they are measured (a series-elastic or spring joint with an encoder: a
/// "sensed passive" joint); an inverse solve holds the serial DoFs (the targets) and, optionally,
/// more DoFs the caller fixes. A held DoF is never moved: if the loops do not close with it held but
/// do close once it is freed, the status is KnownJointMoved (forward) or TargetNotMet (inverse),
/// and LoopSolverResult::moved_v / moved name the DoF that would have had to move most and by how
/// much (found by a second, diagnostic solve with the held DoFs free, run only on failure).
///
/// Failure (status != Success) leaves the caller's q / v / a untouched; `data` and `ld` are
/// workspaces and hold the last iterate either way. Nothing allocates, nothing throws.
#include <algorithm>
#include <cmath>
#include <limits>

#include "spwbc/loops/constraints.hpp"

namespace spwbc {

enum class LoopSolverStatus : std::uint8_t {
  Success,        ///< converged: ‖φ‖∞ (or the velocity / acceleration residual) within tolerance
  MaxIterations,  ///< the iteration cap was reached while still converging
  Unreachable,    ///< no solution within the joint bounds / the geometry (residual stalls)
  Singular,       ///< the unknown columns of J_l lost rank (e.g. a crank aligned with its rod)
  InvalidInput,   ///< non-finite numbers in the inputs or the iterate
  KnownJointMoved,  ///< forward: the loops close only if a DoF declared known (sensed) moves
  TargetNotMet,     ///< inverse: the loops close only if a serial target (or a held DoF) moves:
                    ///< inconsistent targets, or the unknowns' bounds do not allow them
};

constexpr const char* to_string(LoopSolverStatus s) {
  switch (s) {
    case LoopSolverStatus::Success: return "success";
    case LoopSolverStatus::MaxIterations: return "max-iterations";
    case LoopSolverStatus::Unreachable: return "unreachable";
    case LoopSolverStatus::Singular: return "singular";
    case LoopSolverStatus::InvalidInput: return "invalid-input";
    case LoopSolverStatus::KnownJointMoved: return "known-joint-moved";
    case LoopSolverStatus::TargetNotMet: return "target-not-met";
  }
  return "unknown";
}

struct LoopSolverOptions {
  int max_iterations = 30;        ///< Newton steps at most (worst-case time bound)
  Scalar tolerance = 1e-12;       ///< position: ‖φ‖∞ [m, rad]; velocity/acceleration: ‖A x - b‖∞ / max(1, ‖b‖∞)
  Scalar max_step = 0.5;          ///< largest |δ| per Newton step [rad]; longer steps are scaled down
  Scalar rank_tolerance = 1e-10;  ///< Cholesky pivot / largest diagonal below which a direction is lost
  bool enforce_bounds = true;     ///< joint position (eq. 7) and velocity (eq. 8) bounds of the unknowns
};

struct LoopSolverResult {
  LoopSolverStatus status = LoopSolverStatus::InvalidInput;
  int iterations = 0;             ///< Newton steps (position) or active-set passes (velocity, acceleration)
  Scalar residual = 0;            ///< final ‖φ‖∞, or the velocity / acceleration residual
  bool bounds_active = false;     ///< some unknown ended at a bound
  /// KnownJointMoved / TargetNotMet: the held DoF (v index) the loops need to move most, and by how
  /// much (|Δ| in the solve's unit: rad or m, rad/s, rad/s²); -1 / 0 otherwise.
  int moved_v = -1;
  Scalar moved = 0;
  bool ok() const { return status == LoopSolverStatus::Success; }
};

/// DoFs whose values are given for one solve (velocity indices of the tree): sensed passive joints
/// for a forward solve, extra held DoFs for an inverse solve (the serial DoFs always are).
template <class LS>
struct LoopKnowns {
  std::array<bool, std::size_t(LS::NV)> v{};
  /// Declares every DoF of body b known.
  constexpr LoopKnowns& body(int b) {
    for (int k = 0; k < LS::Tree::nvs[std::size_t(b)]; ++k) v[std::size_t(LS::Tree::idx_v[std::size_t(b)] + k)] = true;
    return *this;
  }
};

namespace detail {

/// Cholesky with diagonal pivoting of a symmetric positive semi-definite N×N matrix, stopping at the
/// numerical rank; solve() returns a solution with the lost directions set to zero.
template <int N>
struct PivotedCholesky {
  Mat<N, N> L;
  std::array<int, std::size_t(N)> perm{};
  int rank = 0;

  void compute(const Mat<N, N>& M, Scalar tol) {
    Mat<N, N> A = M;
    L.setZero();
    for (int i = 0; i < N; ++i) perm[std::size_t(i)] = i;
    rank = 0;
    if constexpr (N == 0) return;
    const Scalar dmax = A.diagonal().maxCoeff();
    if (!(dmax > 0)) return;
    const Scalar thr = tol * dmax;
    for (int k = 0; k < N; ++k) {
      int p = k;
      for (int i = k + 1; i < N; ++i)
        if (A(i, i) > A(p, p)) p = i;
      if (!(A(p, p) > thr)) return;
      if (p != k) {
        A.row(k).swap(A.row(p));
        A.col(k).swap(A.col(p));
        L.row(k).swap(L.row(p));
        std::swap(perm[std::size_t(k)], perm[std::size_t(p)]);
      }
      const Scalar d = std::sqrt(A(k, k));
      L(k, k) = d;
      for (int i = k + 1; i < N; ++i) L(i, k) = A(i, k) / d;
      for (int i = k + 1; i < N; ++i)
        for (int j = k + 1; j <= i; ++j) {
          A(i, j) -= L(i, k) * L(j, k);
          A(j, i) = A(i, j);
        }
      rank = k + 1;
    }
  }

  Vec<N> solve(const Vec<N>& b) const {
    Vec<N> z = Vec<N>::Zero();
    for (int i = 0; i < rank; ++i) {
      Scalar s = b[perm[std::size_t(i)]];
      for (int j = 0; j < i; ++j) s -= L(i, j) * z[j];
      z[i] = s / L(i, i);
    }
    for (int i = rank - 1; i >= 0; --i) {
      Scalar s = z[i];
      for (int j = i + 1; j < rank; ++j) s -= L(j, i) * z[j];
      z[i] = s / L(i, i);
    }
    Vec<N> x = Vec<N>::Zero();
    for (int i = 0; i < rank; ++i) x[perm[std::size_t(i)]] = z[i];
    return x;
  }
};

/// Unpivoted Cholesky M = L Lᵀ of a small fixed-size SPD matrix, unrolled (Eigen's LLT works on
/// dynamic blocks internally and is several times slower at these sizes). L's diagonal holds the
/// reciprocals 1/L(k,k). Returns the smallest pivot L(k,k)² (≤ 0 if M is not positive definite).
template <int N>
Scalar smallCholesky(const Mat<N, N>& M, Mat<N, N>& L) {
  Scalar minPivot = std::numeric_limits<Scalar>::infinity();
  for (int j = 0; j < N; ++j) {
    Scalar d = M(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    minPivot = std::min(minPivot, d);
    if (!(d > 0)) return d;
    const Scalar inv = 1.0 / std::sqrt(d);
    L(j, j) = inv;
    for (int i = j + 1; i < N; ++i) {
      Scalar s = M(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s * inv;
    }
  }
  return minPivot;
}
/// Solves L Lᵀ y = b with L from smallCholesky (reciprocal diagonal).
template <int N>
Vec<N> smallCholeskySolve(const Mat<N, N>& L, const Vec<N>& b) {
  Vec<N> y;
  for (int i = 0; i < N; ++i) {
    Scalar s = b[i];
    for (int k = 0; k < i; ++k) s -= L(i, k) * y[k];
    y[i] = s * L(i, i);
  }
  for (int i = N - 1; i >= 0; --i) {
    Scalar s = y[i];
    for (int k = i + 1; k < N; ++k) s -= L(k, i) * y[k];
    y[i] = s * L(i, i);
  }
  return y;
}

/// min ‖A x - b‖ s.t. lo ≤ x ≤ hi (if `bounded`), minimum norm in the free variables, by
/// clamp-and-re-solve (the most violated free bound is fixed, then the free set is re-solved).
/// Returns Singular if the unclamped A has rank < expected_rank, else Success. `passes` counts the
/// least-squares solves, `active` tells whether a bound was fixed.
/// `held` (optional) marks variables fixed at 0 from the start (known DoFs of the solve).
template <int NC, int NU>
LoopSolverStatus boxMinNormLsq(const Mat<NC, NU>& A, const Vec<NC>& b, const Vec<NU>& lo, const Vec<NU>& hi,
                               bool bounded, int expected_rank, Scalar rank_tol, Vec<NU>& x, int& passes,
                               bool& active, const Vec<NU>* held = nullptr) {
  Vec<NU> freeMask = Vec<NU>::Ones();
  if (held) freeMask -= *held;
  Vec<NU> xb = Vec<NU>::Zero();  // values of the clamped variables
  Mat<NC, NU> Af;
  Mat<NC, NC> M;
  PivotedCholesky<NC> chol;
  active = false;
  passes = 0;
  if (expected_rank == NC && !held) {
    // Fast path (full row rank expected): unpivoted Cholesky of A Aᵀ. A rank loss shows as a
    // (near-)zero pivot at the first dependent row; then fall through to the pivoted solve.
    M.noalias() = A.lazyProduct(A.transpose());
    Mat<NC, NC> L;
    const Scalar thr = rank_tol * M.diagonal().maxCoeff();
    if (smallCholesky<NC>(M, L) > thr) {
      x.noalias() = A.transpose().lazyProduct(smallCholeskySolve<NC>(L, b));
      passes = 1;
      bool inside = true;
      if (bounded)
        for (int i = 0; i < NU; ++i) inside = inside && x[i] >= lo[i] && x[i] <= hi[i];
      if (inside) return LoopSolverStatus::Success;
    }
  }
  for (int pass = 0; pass <= NU; ++pass) {
    ++passes;
    // Small fixed sizes: lazyProduct keeps Eigen off its GEMM path (no blocking, no heap).
    Vec<NC> r = b;
    if (pass == 0 && !held) {
      Af = A;
    } else {
      Af = A * freeMask.asDiagonal();
      r.noalias() -= A.lazyProduct(xb);
    }
    M.noalias() = Af.lazyProduct(Af.transpose());
    chol.compute(M, rank_tol);
    if (pass == 0 && chol.rank < expected_rank) return LoopSolverStatus::Singular;
    x.noalias() = Af.transpose().lazyProduct(chol.solve(r));
    x += xb;
    if (!bounded) break;
    int worst = -1;
    Scalar wv = 0;
    for (int i = 0; i < NU; ++i) {
      if (freeMask[i] == 0) continue;
      const Scalar v = std::max(lo[i] - x[i], x[i] - hi[i]);
      if (v > wv) { wv = v; worst = i; }
    }
    if (worst < 0) break;
    xb[worst] = x[worst] < lo[worst] ? lo[worst] : hi[worst];
    freeMask[worst] = 0;
    active = true;
    if (pass == NU) x = x.cwiseMax(lo).cwiseMin(hi);
  }
  return LoopSolverStatus::Success;
}

/// The unknowns of a solve: forward (passive DoFs in the loops), inverse (parallel DoFs in the
/// loops), or every non-base DoF in the loops (the diagnostic solve of TargetNotMet).
enum class Role : std::uint8_t { Forward, Inverse, InLoop };
template <class LS>
constexpr bool inLoopJoint(int k) {
  return LS::in_loop[std::size_t(k)] && LS::Tree::kinds[std::size_t(LS::Tree::bodyOfV(k))] != JointKind::FreeFlyer;
}
template <class LS>
constexpr int countInLoop() {
  int n = 0;
  for (int k = 0; k < LS::NV; ++k) n += inLoopJoint<LS>(k) ? 1 : 0;
  return n;
}
template <class LS, Role R>
struct Unknowns {
  static constexpr int N = R == Role::Forward ? LS::NV_FORWARD : R == Role::Inverse ? LS::NV_INVERSE : countInLoop<LS>();
  static constexpr std::array<int, std::size_t(N)> v = [] {
    if constexpr (R == Role::Forward) {
      return LS::forward_v;
    } else if constexpr (R == Role::Inverse) {
      return LS::inverse_v;
    } else {
      std::array<int, std::size_t(N)> r{};
      int n = 0;
      for (int k = 0; k < LS::NV; ++k)
        if (inLoopJoint<LS>(k)) r[std::size_t(n++)] = k;
      return r;
    }
  }();
  static constexpr bool containsV(int k) {
    for (int u : v)
      if (u == k) return true;
    return false;
  }
  /// q index of each unknown that is a revolute coordinate (bounded in position), else -1.
  static constexpr std::array<int, std::size_t(N)> revolute_q = [] {
    std::array<int, std::size_t(N)> r{};
    for (int i = 0; i < N; ++i) {
      const int b = LS::Tree::bodyOfV(v[std::size_t(i)]);
      r[std::size_t(i)] = LS::Tree::kinds[std::size_t(b)] == JointKind::Revolute ? LS::Tree::idx_q[std::size_t(b)] : -1;
    }
    return r;
  }();
};

/// Structural rank of the unknown columns (a lower bound for InLoop, which contains both sets),
/// minus the held columns (removing k columns lowers the rank by at most k).
template <class LS, Role R>
int expectedRank(const LoopModel<LS>& lm, int held = 0) {
  const int full = std::min(LS::NC, Unknowns<LS, R>::N);
  const int f = lm.rank_forward >= 0 ? lm.rank_forward : std::min(LS::NC, LS::NV_FORWARD);
  const int i = lm.rank_inverse >= 0 ? lm.rank_inverse : std::min(LS::NC, LS::NV_INVERSE);
  const int r = R == Role::Forward ? (lm.rank_forward >= 0 ? f : full)
                                   : R == Role::Inverse ? (lm.rank_inverse >= 0 ? i : full) : std::max(f, i);
  return std::max(0, r - held);
}

template <class LS, Role R>
void gatherColumns(const LoopData<LS>& ld, Mat<LS::NC, Unknowns<LS, R>::N>& A) {
  using U = Unknowns<LS, R>;
  for (int i = 0; i < U::N; ++i) A.col(i) = ld.J.col(U::v[std::size_t(i)]);
}

/// Held mask over the unknowns of role R from the per-DoF known flags (nullptr: none); returns
/// the number of held unknowns.
template <class LS, Role R>
int heldMask(const std::array<bool, std::size_t(LS::NV)>* known, Vec<Unknowns<LS, R>::N>& held) {
  using U = Unknowns<LS, R>;
  int n = 0;
  for (int i = 0; i < U::N; ++i) {
    const bool h = known && (*known)[std::size_t(U::v[std::size_t(i)])];
    held[i] = h ? 1.0 : 0.0;
    n += h ? 1 : 0;
  }
  return n;
}

template <class LS, Role R>
LoopSolverResult solvePosition(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                               const LoopModel<LS>& lm, LoopData<LS>& ld, Vec<LS::NQ>& q,
                               const LoopSolverOptions& opt, const std::array<bool, std::size_t(LS::NV)>* known = nullptr) {
  using Tree = typename LS::Tree;
  using U = Unknowns<LS, R>;
  constexpr int NU = U::N;
  LoopSolverResult res;
  if (!q.allFinite()) return res;
  Vec<LS::NQ> qw = q;
  Mat<LS::NC, NU> A;
  Vec<NU> lo, hi, dx;
  Vec<LS::NV> dv = Vec<LS::NV>::Zero();
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  Scalar prev = inf;
  int stall = 0;
  Vec<NU> held;
  const int nheld = heldMask<LS, R>(known, held);
  const int rank = expectedRank<LS, R>(lm, nheld);
  for (int it = 0;; ++it) {
    // Placements and φ first; the Jacobians only if another Newton step is needed.
    forwardKinematics(model, data, qw);
    computeLoopResidual(model, data, lm, ld);
    res.iterations = it;
    if (!ld.phi.allFinite()) {
      res.status = LoopSolverStatus::InvalidInput;
      return res;
    }
    res.residual = LS::NC > 0 ? ld.phi.cwiseAbs().maxCoeff() : 0.0;
    if (res.residual <= opt.tolerance) {
      q = qw;
      res.status = LoopSolverStatus::Success;
      return res;
    }
    stall = res.residual > 0.9 * prev ? stall + 1 : 0;
    if (stall >= 3) {
      res.status = LoopSolverStatus::Unreachable;
      return res;
    }
    if (it >= opt.max_iterations) {
      res.status = res.bounds_active ? LoopSolverStatus::Unreachable : LoopSolverStatus::MaxIterations;
      return res;
    }
    prev = res.residual;
    jointJacobiansFromPlacements(model, data);
    loopJacobianFromFrames<LS, false>(data, ld);
    gatherColumns<LS, R>(ld, A);
    for (int i = 0; i < NU; ++i) {
      const int iq = U::revolute_q[std::size_t(i)];
      if (iq >= 0) {
        lo[i] = model.lowerPositionLimit[iq] - qw[iq];
        hi[i] = model.upperPositionLimit[iq] - qw[iq];
      } else {
        lo[i] = -inf;
        hi[i] = inf;
      }
    }
    int passes = 0;
    const LoopSolverStatus st = boxMinNormLsq<LS::NC, NU>(A, Vec<LS::NC>(-ld.phi), lo, hi, opt.enforce_bounds, rank,
                                                          opt.rank_tolerance, dx, passes, res.bounds_active,
                                                          nheld > 0 ? &held : nullptr);
    if (st != LoopSolverStatus::Success) {
      res.status = st;
      return res;
    }
    const Scalar m = NU > 0 ? dx.cwiseAbs().maxCoeff() : 0.0;
    if (m > opt.max_step) dx *= opt.max_step / m;
    for (int i = 0; i < NU; ++i) dv[U::v[std::size_t(i)]] = dx[i];
    staticFor<Tree::NB>([&](auto I) {
      constexpr int b = I;
      using J = typename Tree::template JointAt<b>;
      if constexpr (J::NV > 0 && U::containsV(Tree::idx_v[b]))
        J::integrate(qw.template segment<J::NQ>(Tree::idx_q[b]), dv.template segment<J::NV>(Tree::idx_v[b]),
                     qw.template segment<J::NQ>(Tree::idx_q[b]));
    });
  }
}

/// Shared by the velocity and acceleration solvers: A x = b for the unknowns, b given.
/// Held unknowns keep their values in `out` (b already contains their contribution).
template <class LS, Role R>
LoopSolverResult solveLinear(const Model<typename LS::Tree>& model, const LoopModel<LS>& lm, const LoopData<LS>& ld,
                             const Vec<LS::NC>& b, bool velocityBounds, Vec<LS::NV>& out,
                             const LoopSolverOptions& opt, const std::array<bool, std::size_t(LS::NV)>* known) {
  using U = Unknowns<LS, R>;
  constexpr int NU = U::N;
  LoopSolverResult res;
  Mat<LS::NC, NU> A;
  gatherColumns<LS, R>(ld, A);
  Vec<NU> held;
  const int nheld = heldMask<LS, R>(known, held);
  Vec<NU> lo, hi, x;
  for (int i = 0; i < NU; ++i) {
    const Scalar lim = model.velocityLimit[U::v[std::size_t(i)]];
    lo[i] = -lim;
    hi[i] = lim;
  }
  const LoopSolverStatus st =
      boxMinNormLsq<LS::NC, NU>(A, b, lo, hi, velocityBounds && opt.enforce_bounds, expectedRank<LS, R>(lm, nheld),
                                opt.rank_tolerance, x, res.iterations, res.bounds_active, nheld > 0 ? &held : nullptr);
  if (st != LoopSolverStatus::Success) {
    res.status = st;
    return res;
  }
  res.residual = LS::NC > 0 ? (A.lazyProduct(x) - b).cwiseAbs().maxCoeff() : 0.0;
  const Scalar scale = std::max(Scalar(1), LS::NC > 0 ? b.cwiseAbs().maxCoeff() : Scalar(0));
  if (!x.allFinite()) {
    res.status = LoopSolverStatus::InvalidInput;
    return res;
  }
  if (res.residual > opt.tolerance * scale) {
    res.status = LoopSolverStatus::Unreachable;
    return res;
  }
  for (int i = 0; i < NU; ++i)
    if (held[i] == 0) out[U::v[std::size_t(i)]] = x[i];
  res.status = LoopSolverStatus::Success;
  return res;
}

template <class LS, Role R>
LoopSolverResult solveVelocity(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                               const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q, Vec<LS::NV>& v,
                               const LoopSolverOptions& opt, const std::array<bool, std::size_t(LS::NV)>* known = nullptr) {
  using U = Unknowns<LS, R>;
  if (!q.allFinite() || !v.allFinite()) return {};
  computeJointJacobians(model, data, q);
  computeLoopJacobian(model, data, lm, ld);
  Vec<LS::NV> vfix = v;
  for (int u : U::v)
    if (!known || !(*known)[std::size_t(u)]) vfix[u] = 0;
  const Vec<LS::NC> b = -ld.J.lazyProduct(vfix);
  return solveLinear<LS, R>(model, lm, ld, b, true, v, opt, known);
}

template <class LS, Role R>
LoopSolverResult solveAcceleration(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                   const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q,
                                   const Vec<LS::NV>& v, Vec<LS::NV>& a, const LoopSolverOptions& opt,
                                   const std::array<bool, std::size_t(LS::NV)>* known = nullptr) {
  using U = Unknowns<LS, R>;
  if (!q.allFinite() || !v.allFinite() || !a.allFinite()) return {};
  computeJointJacobians(model, data, q);
  computeLoopJacobian(model, data, lm, ld);
  computeBiasAccelerations(model, data, q, v);
  computeLoopBias(model, data, lm, ld);
  Vec<LS::NV> afix = a;
  for (int u : U::v)
    if (!known || !(*known)[std::size_t(u)]) afix[u] = 0;
  const Vec<LS::NC> b = ld.gamma - ld.J.lazyProduct(afix);
  return solveLinear<LS, R>(model, lm, ld, b, false, a, opt, known);
}

/// Failures a diagnostic solve can explain (Singular and InvalidInput stay as they are: a lost rank
/// of the unknown columns is a singularity of the mechanism, whatever the held values).
inline bool explainable(LoopSolverStatus s) {
  return s == LoopSolverStatus::Unreachable || s == LoopSolverStatus::MaxIterations;
}

/// After a failed held solve `r` (role R, held DoFs `known`): solve again with role D (the held DoFs
/// free) on copies; if that closes the loops, report `status` and the held DoF that moved most.
/// `solve(role-tag, x)` runs the level's solver on the copy x; `delta(x0, x1, k)` measures DoF k.
template <class LS, Role D, class Solve, class Delta, class X>
LoopSolverResult diagnose(LoopSolverResult r, LoopSolverStatus status, const std::array<bool, std::size_t(LS::NV)>& known,
                          const X& x0, Solve&& solve, Delta&& delta) {
  if (!explainable(r.status)) return r;
  X x = x0;
  const LoopSolverResult free = solve(x);
  if (!free.ok()) return r;
  r.status = status;
  r.moved = 0;
  r.moved_v = -1;
  for (int k : Unknowns<LS, D>::v)
    if (known[std::size_t(k)]) {
      const Scalar m = std::abs(delta(x0, x, k));
      if (r.moved_v < 0 || m > r.moved) {
        r.moved = m;
        r.moved_v = k;
      }
    }
  return r;
}

/// Known flags of an inverse solve: the serial DoFs in the loops (the targets) plus `extra`.
template <class LS>
std::array<bool, std::size_t(LS::NV)> inverseTargets(const LoopKnowns<LS>* extra) {
  std::array<bool, std::size_t(LS::NV)> t{};
  for (int k : Unknowns<LS, Role::InLoop>::v)
    t[std::size_t(k)] = LS::Tree::mechanisms[std::size_t(LS::Tree::bodyOfV(k))] == Mechanism::Serial;
  if (extra)
    for (int k = 0; k < LS::NV; ++k) t[std::size_t(k)] = t[std::size_t(k)] || extra->v[std::size_t(k)];
  return t;
}

/// |Δ| of DoF k between two configurations (the joint's difference, component of k).
template <class Tree>
Scalar configurationDelta(const Model<Tree>& model, const Vec<Tree::NQ>& q0, const Vec<Tree::NQ>& q1, int k) {
  Vec<Tree::NV> d;
  difference(model, q0, q1, d);
  return d[k];
}

template <class LS>
LoopSolverResult forwardPositionKnown(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                      const LoopModel<LS>& lm, LoopData<LS>& ld, Vec<LS::NQ>& q,
                                      const LoopSolverOptions& opt, const LoopKnowns<LS>& known) {
  const LoopSolverResult r = solvePosition<LS, Role::Forward>(model, data, lm, ld, q, opt, &known.v);
  return diagnose<LS, Role::Forward>(
      r, LoopSolverStatus::KnownJointMoved, known.v, Vec<LS::NQ>(q),
      [&](Vec<LS::NQ>& x) { return solvePosition<LS, Role::Forward>(model, data, lm, ld, x, opt); },
      [&](const Vec<LS::NQ>& a, const Vec<LS::NQ>& b, int k) { return configurationDelta(model, a, b, k); });
}

template <class LS>
LoopSolverResult inversePosition(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                 const LoopModel<LS>& lm, LoopData<LS>& ld, Vec<LS::NQ>& q, const LoopSolverOptions& opt,
                                 const LoopKnowns<LS>* extra) {
  const auto targets = inverseTargets(extra);
  const LoopSolverResult r = solvePosition<LS, Role::Inverse>(model, data, lm, ld, q, opt, extra ? &targets : nullptr);
  return diagnose<LS, Role::InLoop>(
      r, LoopSolverStatus::TargetNotMet, targets, Vec<LS::NQ>(q),
      [&](Vec<LS::NQ>& x) { return solvePosition<LS, Role::InLoop>(model, data, lm, ld, x, opt); },
      [&](const Vec<LS::NQ>& a, const Vec<LS::NQ>& b, int k) { return configurationDelta(model, a, b, k); });
}

template <class LS, Role R, bool Acceleration>
LoopSolverResult linearSolve(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                             const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q, const Vec<LS::NV>* v,
                             Vec<LS::NV>& x, const LoopSolverOptions& opt,
                             const std::array<bool, std::size_t(LS::NV)>* known) {
  if constexpr (Acceleration) return solveAcceleration<LS, R>(model, data, lm, ld, q, *v, x, opt, known);
  else return solveVelocity<LS, R>(model, data, lm, ld, q, x, opt, known);
}

inline Scalar vectorDelta(const auto& a, const auto& b, int k) { return b[k] - a[k]; }

/// Forward velocity / acceleration with optional known (sensed) DoFs.
template <class LS, bool Acceleration>
LoopSolverResult forwardLinear(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                               const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q, const Vec<LS::NV>* v,
                               Vec<LS::NV>& x, const LoopSolverOptions& opt, const LoopKnowns<LS>* known) {
  const LoopSolverResult r =
      linearSolve<LS, Role::Forward, Acceleration>(model, data, lm, ld, q, v, x, opt, known ? &known->v : nullptr);
  if (!known) return r;
  return diagnose<LS, Role::Forward>(
      r, LoopSolverStatus::KnownJointMoved, known->v, Vec<LS::NV>(x),
      [&](Vec<LS::NV>& y) { return linearSolve<LS, Role::Forward, Acceleration>(model, data, lm, ld, q, v, y, opt, nullptr); },
      [](const Vec<LS::NV>& a, const Vec<LS::NV>& b, int k) { return vectorDelta(a, b, k); });
}

/// Inverse velocity / acceleration; TargetNotMet when only a move of a target would close them.
template <class LS, bool Acceleration>
LoopSolverResult inverseLinear(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                               const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q, const Vec<LS::NV>* v,
                               Vec<LS::NV>& x, const LoopSolverOptions& opt, const LoopKnowns<LS>* extra) {
  const auto targets = inverseTargets(extra);
  const LoopSolverResult r =
      linearSolve<LS, Role::Inverse, Acceleration>(model, data, lm, ld, q, v, x, opt, extra ? &targets : nullptr);
  return diagnose<LS, Role::InLoop>(
      r, LoopSolverStatus::TargetNotMet, targets, Vec<LS::NV>(x),
      [&](Vec<LS::NV>& y) { return linearSolve<LS, Role::InLoop, Acceleration>(model, data, lm, ld, q, v, y, opt, nullptr); },
      [](const Vec<LS::NV>& a, const Vec<LS::NV>& b, int k) { return vectorDelta(a, b, k); });
}

}  // namespace detail

/// Measures the structural ranks of the forward / inverse unknown blocks of J_l at the assembly
/// configuration q_ref (where the loops are closed and away from singularities) and stores them in
/// lm.rank_forward / lm.rank_inverse. Call once after filling the LoopModel.
template <class LS>
void initializeLoopModel(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data, LoopModel<LS>& lm,
                         LoopData<LS>& ld, const Vec<LS::NQ>& q_ref, Scalar rank_tolerance = 1e-10) {
  computeJointJacobians(model, data, q_ref);
  computeLoopJacobian(model, data, lm, ld);
  auto rankOf = [&](auto fwd) {
    constexpr detail::Role F = decltype(fwd)::value ? detail::Role::Forward : detail::Role::Inverse;
    Mat<LS::NC, detail::Unknowns<LS, F>::N> A;
    detail::gatherColumns<LS, F>(ld, A);
    detail::PivotedCholesky<LS::NC> chol;
    chol.compute(Mat<LS::NC, LS::NC>(A.lazyProduct(A.transpose())), rank_tolerance);
    return chol.rank;
  };
  lm.rank_forward = rankOf(std::true_type{});
  lm.rank_inverse = rankOf(std::false_type{});
}

/// Forward position kinematics (eq. 7): passive loop coordinates from the actuated ones (and the
/// rest of q), iterated from the passive values in q (warm start). q is updated only on Success.
template <class LS>
LoopSolverResult solveForwardPosition(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                      const LoopModel<LS>& lm, LoopData<LS>& ld, Vec<LS::NQ>& q,
                                      const LoopSolverOptions& opt = {}) {
  return detail::solvePosition<LS, detail::Role::Forward>(model, data, lm, ld, q, opt);
}
/// The same with sensed passive DoFs `known` held at their values in q (encoders on passive
/// joints); KnownJointMoved if the loops close only when one of them moves.
template <class LS>
LoopSolverResult solveForwardPosition(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                      const LoopModel<LS>& lm, LoopData<LS>& ld, Vec<LS::NQ>& q,
                                      const LoopKnowns<LS>& known, const LoopSolverOptions& opt = {}) {
  return detail::forwardPositionKnown(model, data, lm, ld, q, opt, known);
}
/// Forward velocity kinematics (eq. 8): passive loop velocities from the others, at a closed q
/// (optionally with sensed passive velocities `known` held at their values in v).
template <class LS>
LoopSolverResult solveForwardVelocity(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                      const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q,
                                      Vec<LS::NV>& v, const LoopSolverOptions& opt = {}) {
  return detail::forwardLinear<LS, false>(model, data, lm, ld, q, nullptr, v, opt, static_cast<const LoopKnowns<LS>*>(nullptr));
}
template <class LS>
LoopSolverResult solveForwardVelocity(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                      const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q,
                                      Vec<LS::NV>& v, const LoopKnowns<LS>& known, const LoopSolverOptions& opt = {}) {
  return detail::forwardLinear<LS, false>(model, data, lm, ld, q, nullptr, v, opt, &known);
}
/// Forward acceleration kinematics (eq. 6 as the objective): passive loop accelerations so that
/// J_l v̇ = γ, at a closed (q, v) (optionally with known accelerations held).
template <class LS>
LoopSolverResult solveForwardAcceleration(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                          const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q,
                                          const Vec<LS::NV>& v, Vec<LS::NV>& a, const LoopSolverOptions& opt = {}) {
  return detail::forwardLinear<LS, true>(model, data, lm, ld, q, &v, a, opt, nullptr);
}
template <class LS>
LoopSolverResult solveForwardAcceleration(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                          const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q,
                                          const Vec<LS::NV>& v, Vec<LS::NV>& a, const LoopKnowns<LS>& known,
                                          const LoopSolverOptions& opt = {}) {
  return detail::forwardLinear<LS, true>(model, data, lm, ld, q, &v, a, opt, &known);
}
/// Inverse position kinematics / SPIK (eq. 7 with the parallel DoFs as unknowns): motor (and rod)
/// coordinates that realise the serial coordinates in q (e.g. ankle pitch/roll targets).
/// TargetNotMet (moved_v: the serial DoF) when the loops close only with a target moved:
/// inconsistent targets, or motors at their bounds. `held` (overload) holds more DoFs (parallel
/// ones the caller treats as targets too) at their values in q.
template <class LS>
LoopSolverResult solveInversePosition(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                      const LoopModel<LS>& lm, LoopData<LS>& ld, Vec<LS::NQ>& q,
                                      const LoopSolverOptions& opt = {}) {
  return detail::inversePosition<LS>(model, data, lm, ld, q, opt, nullptr);
}
template <class LS>
LoopSolverResult solveInversePosition(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                      const LoopModel<LS>& lm, LoopData<LS>& ld, Vec<LS::NQ>& q,
                                      const LoopKnowns<LS>& held, const LoopSolverOptions& opt = {}) {
  return detail::inversePosition(model, data, lm, ld, q, opt, &held);
}
/// Inverse velocity kinematics (eq. 8, parallel unknowns): motor rates from serial rates.
template <class LS>
LoopSolverResult solveInverseVelocity(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                      const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q,
                                      Vec<LS::NV>& v, const LoopSolverOptions& opt = {}) {
  return detail::inverseLinear<LS, false>(model, data, lm, ld, q, nullptr, v, opt, nullptr);
}
/// Inverse acceleration kinematics: parallel accelerations with J_l v̇ = γ from serial accelerations.
template <class LS>
LoopSolverResult solveInverseAcceleration(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data,
                                          const LoopModel<LS>& lm, LoopData<LS>& ld, const Vec<LS::NQ>& q,
                                          const Vec<LS::NV>& v, Vec<LS::NV>& a, const LoopSolverOptions& opt = {}) {
  return detail::inverseLinear<LS, true>(model, data, lm, ld, q, &v, a, opt, nullptr);
}

}  // namespace spwbc
