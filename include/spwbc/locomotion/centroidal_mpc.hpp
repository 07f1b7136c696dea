#pragma once
/// @file centroidal_mpc.hpp
/// Convex centroidal MPC of a biped with foot wrenches, after Di Carlo et al. 2018 ("Dynamic
/// locomotion in the MIT Cheetah 3 through convex model-predictive control"); docs/locomotion.md,
/// eqs. M1-M9.
///
/// State x = [Θ; c; ω; ċ] (12): Z-Y-X Euler angles, CoM, world angular velocity, CoM velocity.
/// Input per step: the wrench u_i = [n_i; f_i] of each foot in contact, about its sole centre p_i,
/// world axes (the convention of the WBC's contact-wrench task, eq. 19). Linearised about the
/// reference yaw ψ_k and a CoM c_k (small roll and pitch, ω x Iω dropped):
///   Θ̇ = Rz(ψ_k)ᵀ ω,   ċ = v                                                        (M1)
///   ω̇ = I_k⁻¹ Σ_i (n_i + (p_i - c_k) x f_i),   I_k = Rz(ψ_k) I_body Rz(ψ_k)ᵀ            (M2)
///   v̇ = Σ_i f_i / m + g                                                               (M3)
/// discretised exactly for inputs held over dt (the continuous system is nilpotent of order 2):
///   x_{k+1} = A_k x_k + B_k u_k + d,   A_k = [1 0 T dt 0; 0 1 0 dt; 0 0 1 0; 0 0 0 1],
///   B_k = [T dt²/2 B_ω; dt²/2 B_v; dt B_ω; dt B_v],   d = [0; g dt²/2; 0; g dt]          (M4)
/// and condensed: X = [x_1; ...; x_N] = Γ U + X_free                                       (M5)
///   min_U  1/2 (X - X_ref)ᵀ Q (X - X_ref) + 1/2 (U - U_ref)ᵀ R (U - U_ref)
///   ->  H = Γᵀ Q Γ + R,   g = Γᵀ Q (X_free - X_ref) - R U_ref                              (M6)
/// (U_ref: m|g| shared equally by the feet in contact), subject to, per foot in contact and step,
/// in the sole axes ' (sole yaw ψ_f, flat ground):
///   |f_x'|, |f_y'| <= μ f_z (friction pyramid),   |n_x'| <= W f_z, |n_y'| <= L f_z (CoP in the
///   sole of half-width W, half-length L),   |n_z'| <= μ_t f_z,   f_min <= f_z <= f_max     (M7)
/// Feet in swing or flight have no variables at all: their wrench is exactly zero (M8). Only the
/// wrenches of feet in contact are QP variables (6 per foot and step, at most 12 N). Five of the
/// ten rows of M7 become simple bounds through the change of variables (per foot and step)
///   y = [n_x' + W f_z; n_y' + L f_z; n_z' + μ_t f_z; f_x' + μ f_z; f_y' + μ f_z; f_z],
///   u = G y,   y_6 in [f_min, f_max],  y_1..5 >= 0,  y_1 - 2W y_6 <= 0, ..., y_5 - 2μ y_6 <= 0
/// which leaves 5 rows per foot and step (at most 10 N). With Eigen's 128 kB limit on one
/// fixed-size object, the (12 N)² Hessian caps the horizon at N = 10.
/// The lever arms of M2 are taken about the mid-step CoM c_k = (c(t_k) + c(t_k+1)) / 2 of the
/// reference in a first pass and, with `relinearizations` = 1 (default), of the trajectory
/// predicted by that pass in a warm-started second.
///
/// Fallback (M9): when the input is not finite or the QP does not return Optimal, the outputs are
/// the quasi-static reference: the state x0 propagated at constant velocity with zero
/// feed-forward acceleration, and m|g| split between the feet in contact so that their centre of
/// pressure is the projection of the CoM on the segment between the sole centres (zero moments,
/// zero in flight). status() says which; no output is ever NaN.
///
/// Memory: the object holds the QP (several (12N)² matrices, ~0.6 MB for N = 10); make it static
/// or a member, never a stack temporary. solve() performs no heap allocation and throws nothing.
#include "spwbc/locomotion/srb_model.hpp"
#include "spwbc/qp/dense_qp.hpp"
#include "spwbc/wbc/references.hpp"

#include <array>
#include <cstdint>

namespace spwbc::locomotion {

enum class MpcStatus : std::uint8_t {
  NotSolved,     ///< solve() not called yet (outputs: x0 = 0 hold, zero wrenches)
  Optimal,       ///< QP optimal; outputs are the MPC solution
  QpFailed,      ///< QP not optimal (qpStatus() says why); outputs are the M9 fallback
  InvalidInput,  ///< non-finite state, reference or foot data; outputs are the M9 fallback
};

constexpr const char* to_string(MpcStatus s) {
  switch (s) {
    case MpcStatus::NotSolved: return "NotSolved";
    case MpcStatus::Optimal: return "Optimal";
    case MpcStatus::QpFailed: return "QpFailed";
    case MpcStatus::InvalidInput: return "InvalidInput";
  }
  return "?";
}

using MpcState = Vec<12>;  ///< [Θ (roll, pitch, yaw); c; ω (world); ċ]

/// MPC state of a body frame with rotation R, and of the CoM (c, ċ), ω in world axes.
inline MpcState mpcState(const Matrix3& R, const Vector3& c, const Vector3& omega, const Vector3& cdot,
                         Scalar yaw_near = 0.0) {
  MpcState x;
  x << eulerZYXFromRotation(R, yaw_near), c, omega, cdot;
  return x;
}

struct MpcSettings {
  Scalar dt = 0.04;  ///< prediction step [s]
  /// Diagonal of Q (per state, repeated every step): Θ, c, ω, ċ.
  MpcState q_weights = (MpcState() << 200, 200, 50, 20, 20, 500, 1, 1, 1, 10, 10, 20).finished();
  Scalar r_moment = 1e-4;  ///< R on n_i
  Scalar r_force = 1e-6;   ///< R on f_i - f_ref
  Scalar friction = 0.6;      ///< μ of M7
  Scalar half_length = 0.11;  ///< L of M7 (sole half-length about the sole centre) [m]
  Scalar half_width = 0.05;   ///< W of M7 [m]
  Scalar torsion = 0.03;      ///< μ_t of M7 [m]
  Scalar fz_min = 0.0, fz_max = 1500.0;  ///< [N]
  /// Re-solves with the lever arms of M2 about the CoM predicted by the previous pass (warm
  /// started); 0: levers about the reference CoM only (as Di Carlo et al.).
  int relinearizations = 1;
};

/// One MPC problem: the measured state, the reference trajectory and the contact plan.
template <int N>
struct MpcInput {
  MpcState x0 = MpcState::Zero();
  std::array<MpcState, N> x_ref{};                  ///< reference of x_1 ... x_N
  std::array<std::array<bool, 2>, N> contact{};     ///< foot in contact during step k (u_k)
  std::array<std::array<Vector3, 2>, N> foot{};     ///< sole centre during step k, world
  std::array<std::array<Scalar, 2>, N> foot_yaw{};  ///< sole yaw during step k
};

/// What the references of a solve read (eqs. 18-19): the predicted states x_0 ... x_N, per step
/// the SRB acceleration [ω̇; c̈], the foot wrenches and Rz(ψ_k)ᵀ, with the step length and the
/// body's CoM offset of the solve. A plain fixed-size struct: it can be copied out of the solver
/// and handed to another thread (LocomotionPlanner's external MPC).
template <int N>
struct MpcTrajectory {
  std::array<MpcState, N + 1> X{};
  std::array<Vector6, N> acc{};
  std::array<std::array<Force, 2>, N> U{};
  std::array<Matrix3, N> T{};
  Scalar dt = 0.04;
  Vector3 com_in_body = Vector3::Zero();
  MpcStatus status = MpcStatus::NotSolved;

  /// Predicted state at time tau >= 0 after the solve: exact solution of M1-M3 with u_k held.
  MpcState stateAt(Scalar tau) const {
    int k = 0;
    Scalar t = 0.0;
    locate(tau, k, t);
    const MpcState& x = X[std::size_t(k)];
    const Vector6& a = acc[std::size_t(k)];
    MpcState r;
    r.template segment<3>(0) =
        x.template segment<3>(0) + T[std::size_t(k)] * (x.template segment<3>(6) * t + 0.5 * t * t * a.template head<3>());
    r.template segment<3>(3) = x.template segment<3>(3) + x.template segment<3>(9) * t + 0.5 * t * t * a.template tail<3>();
    r.template segment<3>(6) = x.template segment<3>(6) + a.template head<3>() * t;
    r.template segment<3>(9) = x.template segment<3>(9) + a.template tail<3>() * t;
    return r;
  }
  /// Body (pelvis) reference of eq. 18 at time tau after the solve: the SRB is rigid, so the body
  /// origin is c - r (r = R com_in_body), with ṗ = ċ - ω x r, p̈ = c̈ - ω̇ x r - ω x (ω x r).
  wbc::FrameReference bodyReference(Scalar tau) const {
    int k = 0;
    Scalar t = 0.0;
    locate(tau, k, t);
    const MpcState x = stateAt(tau);
    const Vector6& a = acc[std::size_t(k)];
    wbc::FrameReference ref;
    ref.R = rotationFromEulerZYX(x.template head<3>());
    const Vector3 r = ref.R * com_in_body;
    const Vector3 w = x.template segment<3>(6);
    ref.p = x.template segment<3>(3) - r;
    ref.twist << w, x.template segment<3>(9) - w.cross(r);
    ref.accel << a.template head<3>(), a.template tail<3>() - a.template head<3>().cross(r) - w.cross(w.cross(r));
    return ref;
  }
  /// Contact wrench reference f^mpc of eq. 19 for foot `side` at time tau after the solve.
  Force wrenchAt(Scalar tau, int side) const {
    int k = 0;
    Scalar t = 0.0;
    locate(tau, k, t);
    return U[std::size_t(k)][std::size_t(side != 0)];
  }

 private:
  void locate(Scalar tau, int& k, Scalar& t) const {
    const Scalar h = dt > 0.0 ? dt : 1.0;
    if (!(tau > 0.0)) tau = 0.0;
    const Scalar kk = std::floor(tau / h);
    k = kk >= Scalar(N - 1) ? N - 1 : int(kk);
    t = tau - h * k;
    if (t > h) t = h;  // beyond the horizon: hold the end of the last step
  }
};

template <int N>
class CentroidalMpc {
  static_assert(N >= 1, "CentroidalMpc: horizon N must be positive");
  static_assert(N <= 10, "CentroidalMpc: the (12N)^2 QP Hessian exceeds Eigen's fixed-size limit for N > 10");

 public:
  static constexpr int kHorizon = N;
  static constexpr int NX = 12;
  static constexpr int kRowsPerFoot = 5;
  static constexpr int kMaxVariables = 12 * N;
  static constexpr int kMaxInequalities = 2 * kRowsPerFoot * N;
  using Qp = qp::DenseQp<kMaxVariables, 0, kMaxInequalities>;

  SrbModel model;
  MpcSettings settings;

  CentroidalMpc() { reset(); }
  CentroidalMpc(const CentroidalMpc&) = delete;
  CentroidalMpc& operator=(const CentroidalMpc&) = delete;

  void reset() {
    status_ = MpcStatus::NotSolved;
    last_x0_.setZero();
    for (auto& x : traj_.X) x.setZero();
    for (auto& a : traj_.acc) a.setZero();
    for (auto& u : traj_.U) u = {Force::Zero(), Force::Zero()};
    for (auto& T : traj_.T) T.setIdentity();
    n_ = ni_ = 0;
    snapshot();
  }

  /// Builds (M4-M7) and solves the condensed QP; on failure fills the M9 fallback.
  MpcStatus solve(const MpcInput<N>& in) {
    if (!inputFinite(in) || !(settings.dt > 0.0) || !(model.mass > 0.0)) return fallback(in, MpcStatus::InvalidInput);
    x0_ = in.x0;
    x0_(2) = in.x_ref[0](2) + wrapAngle(in.x0(2) - in.x_ref[0](2));
    last_x0_ = x0_;
    // lever arms of M2 about the CoM at mid-step (the CoM moves ~2 cm in a step at 0.5 m/s)
    lever_[0] = 0.5 * (x0_.template segment<3>(3) + in.x_ref[0].template segment<3>(3));
    for (int k = 1; k < N; ++k) {
      lever_[std::size_t(k)] =
          0.5 * (in.x_ref[std::size_t(k - 1)].template segment<3>(3) + in.x_ref[std::size_t(k)].template segment<3>(3));
    }
    const int passes = 1 + (settings.relinearizations > 0 ? settings.relinearizations : 0);
    for (int pass = 0; pass < passes; ++pass) {
      buildDynamics(in);
      buildCost(in);
      buildConstraints();
      if (n_ > 0) {  // a horizon entirely in flight has no variables: X = X_free
        qp_.setDimensions(n_, 0, ni_);
        if (pass == 0) {
          qp_.solve();
        } else {
          qp_.solve(qp_.workingSet());  // same layout: warm start from the previous pass
        }
        if (qp_.status() != qp::QpStatus::Optimal) return fallback(in, MpcStatus::QpFailed);
      }
      extractSolution();
      if (pass + 1 == passes) break;
      // next pass: lever arms of M2 about the predicted CoM instead of the reference CoM
      for (int k = 0; k < N; ++k) {
        lever_[std::size_t(k)] = 0.5 * (traj_.X[std::size_t(k)].template segment<3>(3) + traj_.X[std::size_t(k + 1)].template segment<3>(3));
      }
    }
    status_ = MpcStatus::Optimal;
    snapshot();
    return status_;
  }

  MpcStatus status() const { return status_; }
  qp::QpStatus qpStatus() const { return qp_.status(); }
  int qpIterations() const { return qp_.iterations(); }
  int numVariables() const { return n_; }
  int numInequalities() const { return ni_; }
  const Qp& qp() const { return qp_; }

  /// Predicted state x_k, k = 0 (the measured state) ... N.
  const MpcState& predictedState(int k) const { return traj_.X[std::size_t(clampStep(k, N))]; }
  /// Wrench [n; f] of foot `side` during step k (zero in swing), world axes, about the sole centre.
  const Force& wrench(int k, int side) const { return traj_.U[std::size_t(clampStep(k, N - 1))][std::size_t(side != 0)]; }
  /// CoM about which the lever arms of M2 were taken in step k (in the last pass).
  const Vector3& leverPoint(int k) const { return lever_[std::size_t(clampStep(k, N - 1))]; }
  /// [ω̇; c̈] of the SRB during step k (M2-M3 with u_k; zero in the fallback).
  const Vector6& acceleration(int k) const { return traj_.acc[std::size_t(clampStep(k, N - 1))]; }

  /// Predicted state at time tau >= 0 after the solve (MpcTrajectory::stateAt).
  MpcState stateAt(Scalar tau) const { return traj_.stateAt(tau); }
  /// Body (pelvis) reference of eq. 18 at time tau after the solve (MpcTrajectory::bodyReference).
  wbc::FrameReference bodyReference(Scalar tau) const { return traj_.bodyReference(tau); }
  /// Contact wrench reference f^mpc of eq. 19 for foot `side` at time tau after the solve.
  Force wrenchAt(Scalar tau, int side) const { return traj_.wrenchAt(tau, side); }
  /// The last solve's trajectory (what the three above read), to copy out.
  const MpcTrajectory<N>& trajectory() const { return traj_; }

 private:
  static int clampStep(int k, int hi) { return k < 0 ? 0 : (k > hi ? hi : k); }

  // X = Γ U + X_free (M5), per-step wrenches u = G y and the accelerations of M2-M3
  void extractSolution() {
    const auto U = qp_.x().head(n_);
    Vec<NX * N> X = free_;
    if (n_ > 0) X.noalias() += Gamma_.leftCols(n_) * U;
    traj_.X[0] = x0_;
    for (int k = 0; k < N; ++k) {
      const auto kk = std::size_t(k);
      traj_.X[kk + 1] = X.template segment<NX>(NX * k);
      traj_.acc[kk].setZero();
      traj_.acc[kk].template tail<3>() = model.gravity;
      for (int s = 0; s < 2; ++s) {
        const auto ss = std::size_t(s);
        const int o = var_[kk][ss];
        traj_.U[kk][ss] = o >= 0 ? Force(G_[kk][ss] * U.template segment<6>(o)) : Force::Zero();
        if (o >= 0) traj_.acc[kk].noalias() += Bc_[kk][ss] * U.template segment<6>(o);
      }
    }
  }

  static bool inputFinite(const MpcInput<N>& in) {
    if (!in.x0.allFinite()) return false;
    for (int k = 0; k < N; ++k) {
      const auto kk = std::size_t(k);
      if (!in.x_ref[kk].allFinite()) return false;
      for (int s = 0; s < 2; ++s) {
        const auto ss = std::size_t(s);
        if (in.contact[kk][ss] && (!in.foot[kk][ss].allFinite() || !std::isfinite(in.foot_yaw[kk][ss]))) return false;
      }
    }
    return true;
  }

  // M2-M4: per step, T_k, the input maps [ω̇; v̇] = Bc y of each foot in contact (u = G y), and
  // the condensed Γ (columns: the variables of the feet in contact, step by step) and X_free.
  void buildDynamics(const MpcInput<N>& in) {
    const Scalar dt = settings.dt;
    const Matrix3 Ib_inv = model.inertia.inverse();
    const Scalar c[5] = {settings.half_width, settings.half_length, settings.torsion, settings.friction, settings.friction};
    n_ = 0;
    for (int k = 0; k < N; ++k) {
      const auto kk = std::size_t(k);
      const MpcState& xr = k == 0 ? x0_ : in.x_ref[kk - 1];
      const Matrix3 Rz = rotZ(xr(2));  // linearisation yaw: the reference's
      traj_.T[kk] = Rz.transpose();
      const Matrix3 Iinv = Rz * Ib_inv * Rz.transpose();
      const int nc = int(in.contact[kk][0]) + int(in.contact[kk][1]);
      uref_[kk].setZero();
      if (nc > 0) uref_[kk](5) = -model.mass * model.gravity.z() / nc;
      for (int s = 0; s < 2; ++s) {
        const auto ss = std::size_t(s);
        var_[kk][ss] = in.contact[kk][ss] ? n_ : -1;
        if (!in.contact[kk][ss]) continue;
        n_ += 6;
        Mat<6, 6> Bu;  // [ω̇; v̇] = Bu u (M2-M3)
        Bu.template topLeftCorner<3, 3>() = Iinv;
        Bu.template topRightCorner<3, 3>() = Iinv * skew(Vector3(in.foot[kk][ss] - lever_[kk]));
        Bu.template bottomLeftCorner<3, 3>().setZero();
        Bu.template bottomRightCorner<3, 3>() = Matrix3::Identity() / model.mass;
        // u = G y: u' = M⁻¹ y in the sole axes, u = blockdiag(Rz, Rz) u'
        const Matrix3 Rf = rotZ(in.foot_yaw[kk][ss]);
        Mat<6, 6> Minv = Mat<6, 6>::Identity();
        for (int i = 0; i < 5; ++i) Minv(i, 5) = -c[i];  // rows n_x', n_y', n_z', f_x', f_y'
        Mat<6, 6>& G = G_[kk][ss];
        G.template topRows<3>().noalias() = Rf * Minv.template topRows<3>();
        G.template bottomRows<3>().noalias() = Rf * Minv.template bottomRows<3>();
        Bc_[kk][ss].noalias() = Bu * G;
      }
    }
    // Γ: block (k, j) = A_k ... A_{j+1} B_j for k >= j (row block k holds x_{k+1}), zero above.
    Gamma_.leftCols(n_).setZero();
    for (int j = 0; j < N; ++j) {
      for (int s = 0; s < 2; ++s) {
        const int o = var_[std::size_t(j)][std::size_t(s)];
        if (o < 0) continue;
        const Mat<6, 6>& B = Bc_[std::size_t(j)][std::size_t(s)];
        auto blk = Gamma_.template block<NX, 6>(NX * j, o);
        blk.template middleRows<3>(0).noalias() = (0.5 * dt * dt) * traj_.T[std::size_t(j)] * B.template topRows<3>();
        blk.template middleRows<3>(3) = (0.5 * dt * dt) * B.template bottomRows<3>();
        blk.template middleRows<3>(6) = dt * B.template topRows<3>();
        blk.template middleRows<3>(9) = dt * B.template bottomRows<3>();
        for (int k = j + 1; k < N; ++k) {
          const Mat<NX, 6> prev = Gamma_.template block<NX, 6>(NX * (k - 1), o);
          applyA(k, prev, Gamma_.template block<NX, 6>(NX * k, o));
        }
      }
    }
    // X_free: x_{k+1} = A_k x_k + d
    MpcState x = x0_;
    for (int k = 0; k < N; ++k) {
      MpcState nx;
      applyA(k, x, nx);
      nx.template segment<3>(3) += (0.5 * dt * dt) * model.gravity;
      nx.template segment<3>(9) += dt * model.gravity;
      free_.template segment<NX>(NX * k) = nx;
      x = nx;
    }
  }
  /// out = A_k in (M4) for a 12-row block.
  template <class In, class Out>
  void applyA(int k, const In& in, Out&& out) const {
    const Scalar dt = settings.dt;
    out.template middleRows<3>(0) = in.template middleRows<3>(0);
    out.template middleRows<3>(0).noalias() += dt * traj_.T[std::size_t(k)] * in.template middleRows<3>(6);
    out.template middleRows<3>(3) = in.template middleRows<3>(3) + dt * in.template middleRows<3>(9);
    out.template middleRows<3>(6) = in.template middleRows<3>(6);
    out.template middleRows<3>(9) = in.template middleRows<3>(9);
  }

  // M6: H = Γᵀ Q Γ + Gᵀ R G, g = Γᵀ Q (X_free - X_ref) - Gᵀ R u_ref, with W = Q^{1/2} Γ.
  void buildCost(const MpcInput<N>& in) {
    Vec<NX> sq;
    for (int i = 0; i < NX; ++i) sq(i) = std::sqrt(settings.q_weights(i) > 0.0 ? settings.q_weights(i) : 0.0);
    Vec<NX * N> e;
    for (int k = 0; k < N; ++k) {
      Gamma_w_.template middleRows<NX>(NX * k).leftCols(n_) =
          sq.asDiagonal() * Gamma_.template middleRows<NX>(NX * k).leftCols(n_);
      e.template segment<NX>(NX * k) = sq.cwiseProduct(free_.template segment<NX>(NX * k) - in.x_ref[std::size_t(k)]);
    }
    const auto W = Gamma_w_.leftCols(n_);
    qp_.H.topLeftCorner(n_, n_).noalias() = W.transpose() * W;
    qp_.g.head(n_).noalias() = W.transpose() * e;
    Vector6 r;
    r << Vector3::Constant(settings.r_moment), Vector3::Constant(settings.r_force);
    for (int k = 0; k < N; ++k) {
      for (int s = 0; s < 2; ++s) {
        const int o = var_[std::size_t(k)][std::size_t(s)];
        if (o < 0) continue;
        const Mat<6, 6>& G = G_[std::size_t(k)][std::size_t(s)];
        qp_.H.template block<6, 6>(o, o).noalias() += G.transpose() * r.asDiagonal() * G;
        qp_.g.template segment<6>(o).noalias() -= G.transpose() * (r.asDiagonal() * uref_[std::size_t(k)]);
      }
    }
  }

  // M7 in the variables y: 5 rows per foot in contact and step, the rest simple bounds.
  void buildConstraints() {
    const Scalar c[5] = {settings.half_width, settings.half_length, settings.torsion, settings.friction, settings.friction};
    ni_ = 0;
    qp_.C.topLeftCorner(kMaxInequalities, n_).setZero();
    for (int k = 0; k < N; ++k) {
      for (int s = 0; s < 2; ++s) {
        const int o = var_[std::size_t(k)][std::size_t(s)];
        if (o < 0) continue;
        for (int i = 0; i < 5; ++i) {  // y_i - 2 c_i y_6 <= 0: |u'_i| <= c_i f_z with y_i >= 0
          qp_.C(ni_, o + i) = 1.0;
          qp_.C(ni_, o + 5) = -2.0 * c[i];
          qp_.lo(ni_) = -qp::kInf;
          qp_.hi(ni_) = 0.0;
          ++ni_;
        }
        qp_.lb.template segment<6>(o).setZero();
        qp_.ub.template segment<6>(o).setConstant(qp::kInf);
        qp_.lb(o + 5) = settings.fz_min;
        qp_.ub(o + 5) = settings.fz_max;
      }
    }
  }

  // M9: quasi-static reference.
  MpcStatus fallback(const MpcInput<N>& in, MpcStatus why) {
    status_ = why;
    MpcState x = in.x0.allFinite() ? in.x0 : last_x0_;
    if (!in.x0.allFinite()) x.template tail<6>().setZero();
    if (!x.allFinite()) x.setZero();
    const Scalar dt = settings.dt > 0.0 && std::isfinite(settings.dt) ? settings.dt : 0.0;
    const Scalar w = (model.mass > 0.0 && std::isfinite(model.mass) ? model.mass : 0.0) *
                     (model.gravity.allFinite() ? model.gravity.norm() : 0.0);
    traj_.X[0] = x;
    for (int k = 0; k < N; ++k) {
      const auto kk = std::size_t(k);
      traj_.T[kk] = rotZ(x(2)).transpose();
      traj_.acc[kk].setZero();
      MpcState nx = x;
      nx.template segment<3>(0) += dt * traj_.T[kk] * x.template segment<3>(6);
      nx.template segment<3>(3) += dt * x.template segment<3>(9);
      traj_.X[kk + 1] = nx;
      // split of m|g|: CoP at the projection of the CoM on the segment between the soles
      const bool cl = in.contact[kk][0], cr = in.contact[kk][1];
      Scalar alpha = cl ? 1.0 : 0.0;  // share of the left foot
      if (cl && cr) {
        const Vector3 d = in.foot[kk][0] - in.foot[kk][1];
        const Vector3 cc = x.template segment<3>(3) - in.foot[kk][1];
        const Scalar dd = d.template head<2>().squaredNorm();
        alpha = dd > 1e-12 ? d.template head<2>().dot(cc.template head<2>()) / dd : 0.5;
        alpha = std::isfinite(alpha) ? (alpha < 0.0 ? 0.0 : (alpha > 1.0 ? 1.0 : alpha)) : 0.5;
      }
      traj_.U[kk][0].setZero();
      traj_.U[kk][1].setZero();
      if (cl) traj_.U[kk][0](5) = alpha * w;
      if (cr) traj_.U[kk][1](5) = (1.0 - alpha) * w;
      x = nx;
    }
    snapshot();
    return status_;
  }
  /// Completes traj_ (the solve writes its predicted arrays in place) with this solve's step
  /// length, CoM offset and status.
  void snapshot() {
    traj_.dt = settings.dt;
    traj_.com_in_body = model.com_in_body;
    traj_.status = status_;
  }

  Qp qp_;
  Mat<NX * N, kMaxVariables> Gamma_ = Mat<NX * N, kMaxVariables>::Zero();
  Mat<NX * N, kMaxVariables> Gamma_w_ = Mat<NX * N, kMaxVariables>::Zero();
  Vec<NX * N> free_ = Vec<NX * N>::Zero();
  MpcState x0_ = MpcState::Zero(), last_x0_ = MpcState::Zero();
  std::array<Vector3, N> lever_{};  ///< CoM about which the lever arms of M2 are taken, per step
  std::array<Vector6, N> uref_{};   ///< regularisation target of each foot in contact, per step
  std::array<std::array<Mat<6, 6>, 2>, N> Bc_{}, G_{};  ///< [ω̇; v̇] = Bc y, u = G y
  std::array<std::array<int, 2>, N> var_{};
  int n_ = 0, ni_ = 0;
  MpcStatus status_ = MpcStatus::NotSolved;
  MpcTrajectory<N> traj_;
};

}  // namespace spwbc::locomotion
