#pragma once
/// @file torque_conversion.hpp
/// Series-parallel torque conversion (eq. 10) and the model-error metrics of Table III.
///
/// Given the generalized forces u that the loop forces and the motors must produce at the joints
/// of the spanning tree (the serial WBC's demands τ^d at the serial joints plus the parallel
/// mechanism's own dynamics), eq. 10 finds the loop forces λ_l and the motor torques τ_a:
///     min ‖ [J_laᵀ 1; J_lpᵀ 0] [λ_l; τ_a] − [u_a; u_p] ‖²   s.t.  τ_min ≤ τ_a ≤ τ_max
/// with u_a = Π_a u, u_p = Π_p u (passive rows: the desired torques of passive serial joints such
/// as ankle pitch/roll, zero for ball joints, plus the mechanism's inertial and bias forces).
/// Full dynamics: u = τ^d + H_pm v̇^d + C_pm + g_pm; simplified (Sec. III-A): the inertial term
/// H_pm v̇^d of the mechanism is dropped, u = τ^d + C_pm + g_pm. The mechanism's dynamics
/// (H_pm, C_pm, g_pm) are those of the parallel bodies alone (mechanismModel()).
///
/// Metrics over a trajectory of N samples (after Kumar et al. 2019, Sec. V-B1):
///   NTPE = sqrt(Σ_t ‖τ_full − τ_simp‖²) / sqrt(Σ_t ‖τ_full‖²) · 100 %
///   CPE  = Σ_t Σ_j |(τ_full,j − τ_simp,j) q̇_j| / Σ_t Σ_j |τ_full,j q̇_j| · 100 %
/// over the actuated joints j (motor torques τ, motor rates q̇).
#include <cmath>

#include "spwbc/algorithms/rnea.hpp"
#include "spwbc/qp/dense_qp.hpp"

namespace spwbc::wbc {

/// The model with only the parallel-mechanism bodies' inertias (every other body massless):
/// rnea on it gives H_pm v̇ + C_pm + g_pm of eq. 10.
template <class Tree>
Model<Tree> mechanismModel(const Model<Tree>& m) {
  Model<Tree> pm = m;
  for (int i = 0; i < Tree::NB; ++i)
    if (Tree::mechanisms[std::size_t(i)] != Mechanism::Parallel) pm.inertia[std::size_t(i)] = Inertia::Zero();
  return pm;
}

/// Eq. 10 for one tree with NC loop rows. Create once (holds a small QP workspace).
template <class Tree, int NC>
class TorqueConversion {
 public:
  static constexpr int NV = Tree::NV, NA = Tree::NV_ACTUATED, NP = Tree::NV_PASSIVE;
  static constexpr int NX = NC + NA;
  Vec<NA> tau = Vec<NA>::Zero();       ///< τ_a
  Vec<NC> lambda = Vec<NC>::Zero();    ///< λ_l
  Scalar residual = 0;                 ///< ‖objective residual‖ (0: the demands are met exactly)
  qp::QpStatus status = qp::QpStatus::NotSolved;

  /// u: generalized force demand (NV, base rows ignored); Jl: loop Jacobian (NC×NV).
  qp::QpStatus solve(const Vec<NV>& u, const Mat<NC, NV>& Jl, const Vec<NA>& tau_lo, const Vec<NA>& tau_hi) {
    M_.setZero();
    for (int i = 0; i < NA; ++i) {
      const int k = Tree::actuated_v[std::size_t(i)];
      M_.row(i).template head<NC>() = Jl.col(k).transpose();
      M_(i, NC + i) = 1.0;
      r_(i) = u(k);
    }
    for (int i = 0; i < NP; ++i) {
      const int k = Tree::passive_v[std::size_t(i)];
      M_.row(NA + i).template head<NC>() = Jl.col(k).transpose();
      r_(NA + i) = u(k);
    }
    qp_.setLeastSquares(M_, r_);
    qp_.H.diagonal().template head<NC>().array() += 1e-12;  // rods' spin: λ directions with no effect
    qp_.lb.template head<NC>().setConstant(-qp::kInf);
    qp_.ub.template head<NC>().setConstant(qp::kInf);
    qp_.lb.template tail<NA>() = tau_lo;
    qp_.ub.template tail<NA>() = tau_hi;
    status = qp_.solve();
    const Vec<NX> x = qp_.x();
    lambda = x.template head<NC>();
    tau = x.template tail<NA>();
    residual = (M_ * x - r_).norm();
    return status;
  }

 private:
  Mat<NA + NP, NX> M_ = Mat<NA + NP, NX>::Zero();
  Vec<NA + NP> r_ = Vec<NA + NP>::Zero();
  qp::DenseQp<NX, 0, 0> qp_;
};

/// Accumulates NTPE and CPE (Table III) over a trajectory.
template <int NA>
struct ModelErrorMetrics {
  Scalar sum_dtau2 = 0, sum_tau2 = 0, sum_dpower = 0, sum_power = 0;
  int samples = 0;
  void add(const Vec<NA>& tau_full, const Vec<NA>& tau_simplified, const Vec<NA>& rates) {
    const Vec<NA> d = tau_full - tau_simplified;
    sum_dtau2 += d.squaredNorm();
    sum_tau2 += tau_full.squaredNorm();
    sum_dpower += d.cwiseProduct(rates).cwiseAbs().sum();
    sum_power += tau_full.cwiseProduct(rates).cwiseAbs().sum();
    ++samples;
  }
  /// Normalised torque percent error [%].
  Scalar ntpe() const { return sum_tau2 > 0 ? 100.0 * std::sqrt(sum_dtau2 / sum_tau2) : 0.0; }
  /// Cumulative power percent error [%].
  Scalar cpe() const { return sum_power > 0 ? 100.0 * sum_dpower / sum_power : 0.0; }
};

}  // namespace spwbc::wbc
