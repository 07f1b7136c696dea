#pragma once
// Solver status of the dense QP (dense_qp.hpp) and of the hierarchical QP (hqp.hpp).

namespace spwbc::qp {

/// Outcome of DenseQp::solve() / Hqp::solve(). Every status except Optimal leaves a finite
/// solution vector (the last finite iterate, or zeros when the input itself was unusable).
enum class QpStatus : int {
  NotSolved = 0,   ///< solve() has not been called yet
  Optimal,         ///< the final KKT check passed at QpSettings::kkt_tol (see dense_qp.hpp)
  Infeasible,      ///< proved: a Farkas certificate checked on the data, a violated zero row, or
                   ///< inconsistent dependent equalities
  MaxIterations,   ///< iteration budget (QpSettings::max_iterations, HqpSettings::max_total_iterations)
                   ///< or the verify-and-repair passes exhausted; solution is the last iterate
  NonFiniteInput,  ///< NaN/Inf in H, g, A, b, C, D, or NaN in a bound
  InvalidBounds,   ///< lo > hi, lb > ub, lower bound +inf or upper bound -inf
  NotConvex,       ///< Hessian (plus regularisation) not numerically positive definite
  NumericalError,  ///< a non-finite value appeared, or the KKT residuals on the final active set
                   ///< stayed above kkt_tol after iterative refinement (roundoff too large)
};

constexpr const char* to_string(QpStatus s) noexcept {
  switch (s) {
    case QpStatus::NotSolved: return "NotSolved";
    case QpStatus::Optimal: return "Optimal";
    case QpStatus::Infeasible: return "Infeasible";
    case QpStatus::MaxIterations: return "MaxIterations";
    case QpStatus::NonFiniteInput: return "NonFiniteInput";
    case QpStatus::InvalidBounds: return "InvalidBounds";
    case QpStatus::NotConvex: return "NotConvex";
    case QpStatus::NumericalError: return "NumericalError";
  }
  return "Unknown";
}

}  // namespace spwbc::qp
