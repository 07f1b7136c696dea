#pragma once
/// @file bloesch_ekf.hpp
/// Floating-base state estimator fusing an IMU with leg kinematics: the extended Kalman filter of
/// Bloesch et al. 2013 ("State estimation for legged robots – consistent fusion of leg kinematics
/// and IMU", the paper's ref. [33]). Fixed size (NF feet), no heap, no throw. docs/estimation.md
/// has the derivation, the unobservable directions and the measured accuracy.
///
/// State x = (p, v, R, d_1..d_NF, b_a, b_g):
///   p, v  base (IMU) origin position and velocity, world;     R  world ← base orientation;
///   d_i   contact point of foot i (sole centre), world;        b_a, b_g  accelerometer / gyro biases.
/// Error state ξ (N = 15 + 3 NF), order [ξp, ξv, ξθ, ξd_1..ξd_NF, δb_a, δb_g], in the right-invariant
/// chart of the extended pose (R, v, p, d) (Barrau & Bonnabel; Hartley et al. 2020):
///   R = Exp(ξθ) R̂,  v = Exp(ξθ) v̂ + ξv,  p = Exp(ξθ) p̂ + ξp,  d_i = Exp(ξθ) d̂_i + ξd_i,  b = b̂ + δb.
/// In this chart the unobservable directions (a rotation of everything about gravity, a translation
/// of everything) are the constant vectors ξθ = α e_z and ξp = ξd_i = t, whatever x̂ is, and every
/// F and H below maps them to themselves / to zero. The filter therefore gains no information on
/// yaw or absolute position from its own linearisation (an EKF in the additive chart δv = v − v̂
/// does: a push's horizontal acceleration made a velocity innovation move the yaw by degrees).
///
/// Prediction (IMU: specific force f̃, angular rate ω̃, base frame), u = f̃ − b̂_a, w = ω̃ − b̂_g,
/// a = R̂ u + g (eq. (29)-(33) of Bloesch, first-order hold of the IMU over dt):
///   p̂⁺ = p̂ + v̂ dt + ½ a dt²,  v̂⁺ = v̂ + a dt,  R̂⁺ = R̂ Exp(w dt),  d̂_i⁺ = d̂_i,  b̂⁺ = b̂
/// and P⁺ = F P Fᵀ + Q with F its exact Jacobian in the error coordinates (predictionJacobian).
/// Update of foot i in contact: the leg kinematics measure s_i = Rᵀ (d_i − p) (base frame) with
/// covariance R_s = J Σ_enc Jᵀ + R_0 (encoder noise through the kinematics Jacobian J = ∂s/∂q_enc);
///   H = [−R̂ᵀ, 0, 0, …, R̂ᵀ (foot i), …, 0, 0]
/// gated by the Mahalanobis distance of the innovation (chi-square, 3 DoF) against foot slip.
#include <array>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include <Eigen/Cholesky>

#include "spwbc/estimation/status.hpp"
#include "spwbc/hardware/robot_interface.hpp"
#include "spwbc/spatial/so3.hpp"

namespace spwbc::estimation {

/// Right Jacobian of SO(3): Exp(φ + δ) ≈ Exp(φ) Exp(Jr(φ) δ).
///   Jr(φ) = I − (1 − cos t)/t² [φ]× + (t − sin t)/t³ [φ]×²,  t = |φ|.
inline Matrix3 rightJacobian3(const Vector3& phi) {
  const Scalar t2 = phi.squaredNorm();
  Scalar a, b;
  if (t2 < 1e-8) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const Scalar t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Matrix3::Identity() - a * skew(phi) + b * skewSquare(phi, phi);
}

/// Noise model and tuning. Densities are continuous-time (per √Hz); a sensor sampled at 1/dt with
/// per-sample standard deviation σ has density σ √dt.
struct EkfSettings {
  Vector3 gravity = Vector3(0, 0, -9.81);  ///< g, world [m/s²]
  Scalar acc_noise = 2e-3;       ///< accelerometer white noise [m/s²/√Hz]
  Scalar gyro_noise = 3e-4;      ///< gyro white noise [rad/s/√Hz]
  Scalar acc_bias_walk = 1e-4;   ///< accelerometer bias random walk [m/s³/√Hz]
  Scalar gyro_bias_walk = 1e-5;  ///< gyro bias random walk [rad/s²/√Hz]
  /// Random walk of a foot in contact, base-frame axes [m/√Hz] (Bloesch's w_p: small slip and
  /// rolling of the sole; larger values trust the kinematics less between touchdowns).
  Vector3 foot_noise = Vector3::Constant(2e-3);
  Scalar kinematics_noise = 1.5e-3;  ///< R_0: kinematic model error of s (sole centre vs contact point) [m]
  /// Flat-ground prior: every foot in contact is also measured at the height of the ground [m,
  /// standard deviation]; > 0 makes the base height observable on flat ground (it drifts step by
  /// step otherwise). The ground's height is the estimated height of the first foot that leaves
  /// contact after initialize(), at its lift-off (the initial stance has converged by then); the
  /// prior is off before. 0: off (uneven terrain). Gated at chi-square(1) 99.9 % (10.83), so a step
  /// onto a kerb is skipped.
  Scalar ground_height_noise = 0;
  Scalar mahalanobis_gate = 16.27;   ///< chi-square(3) at 99.9 %: innovations beyond it are rejected
  Scalar slip_inflation = 1e-4;      ///< added to the foot's covariance on each rejection [m²]
  int max_rejections = 20;           ///< consecutive rejections of a foot before it is re-anchored
  Scalar max_dt = 0.05;              ///< longest prediction step [s] (skipped ticks accumulate up to it)
  Scalar max_variance = 1e6;         ///< a covariance diagonal beyond it (or non-finite) is divergence
  Scalar max_speed = 100.0;          ///< |v̂| beyond it [m/s] is divergence
  // Initial standard deviations (initialize(), and the reset after a divergence).
  Scalar init_position = 1e-3, init_velocity = 0.1, init_orientation = 0.02, init_yaw = 0.02;
  Scalar init_acc_bias = 0.05, init_gyro_bias = 0.01;
};

/// Index layout of the error state.
template <int NF>
struct EkfLayout {
  static constexpr int P = 0, V = 3, TH = 6, D = 9, BA = 9 + 3 * NF, BG = 12 + 3 * NF, N = 15 + 3 * NF;
  static constexpr int d(int i) { return D + 3 * i; }
};

/// Nominal state of the filter.
template <int NF>
struct EkfState {
  Vector3 p = Vector3::Zero(), v = Vector3::Zero();
  Matrix3 R = Matrix3::Identity();
  std::array<Vector3, std::size_t(NF)> d{};
  Vector3 ba = Vector3::Zero(), bg = Vector3::Zero();

  bool allFinite() const {
    bool ok = p.allFinite() && v.allFinite() && R.allFinite() && ba.allFinite() && bg.allFinite();
    for (const Vector3& x : d) ok = ok && x.allFinite();
    return ok;
  }
};

/// x ⊞ ξ (error-state injection, the right-invariant chart of the file comment): with E = Exp(ξθ),
/// R = E R̂, v = E v̂ + ξv, p = E p̂ + ξp, d_i = E d̂_i + ξd_i, b = b̂ + δb.
template <int NF>
EkfState<NF> retract(const EkfState<NF>& x, const Vec<EkfLayout<NF>::N>& dx) {
  using L = EkfLayout<NF>;
  EkfState<NF> y = x;
  const Matrix3 E = exp3(dx.template segment<3>(L::TH));
  y.R = E * x.R;
  y.v = E * x.v + dx.template segment<3>(L::V);
  y.p = E * x.p + dx.template segment<3>(L::P);
  for (int i = 0; i < NF; ++i) y.d[std::size_t(i)] = E * x.d[std::size_t(i)] + dx.template segment<3>(L::d(i));
  y.ba += dx.template segment<3>(L::BA);
  y.bg += dx.template segment<3>(L::BG);
  return y;
}

/// y ⊟ x: the error state ξ with retract(x, ξ) = y.
template <int NF>
Vec<EkfLayout<NF>::N> difference(const EkfState<NF>& x, const EkfState<NF>& y) {
  using L = EkfLayout<NF>;
  Vec<L::N> dx;
  const Matrix3 E = y.R * x.R.transpose();
  dx.template segment<3>(L::TH) = log3(E);
  dx.template segment<3>(L::V) = y.v - E * x.v;
  dx.template segment<3>(L::P) = y.p - E * x.p;
  for (int i = 0; i < NF; ++i) dx.template segment<3>(L::d(i)) = y.d[std::size_t(i)] - E * x.d[std::size_t(i)];
  dx.template segment<3>(L::BA) = y.ba - x.ba;
  dx.template segment<3>(L::BG) = y.bg - x.bg;
  return dx;
}

/// How a world-axes rotation δθ enters the invariant chart at x: ξ = δ + M δθ with
/// M = [[p]×; [v]×; I; [d_1]× … [d_NF]×; 0; 0] (ξp = δp + [p]× δθ, ξv = δv + [v]× δθ, ξd_i = δd_i + [d_i]× δθ).
/// The gyro noise and the gyro bias enter the prediction through these columns, and the additive
/// chart's initial covariance is carried over with them.
template <int NF>
Mat<EkfLayout<NF>::N, 3> rotationColumns(const EkfState<NF>& x) {
  using L = EkfLayout<NF>;
  Mat<L::N, 3> M = Mat<L::N, 3>::Zero();
  M.template middleRows<3>(L::P) = skew(x.p);
  M.template middleRows<3>(L::V) = skew(x.v);
  M.template middleRows<3>(L::TH).setIdentity();
  for (int i = 0; i < NF; ++i) M.template middleRows<3>(L::d(i)) = skew(x.d[std::size_t(i)]);
  return M;
}

/// The nonlinear discrete prediction model (file comment): x⁺ = f(x, f̃, ω̃, dt).
template <int NF>
EkfState<NF> predictState(const EkfState<NF>& x, const Vector3& acc, const Vector3& gyro, Scalar dt,
                          const Vector3& gravity) {
  EkfState<NF> y = x;
  const Vector3 a = x.R * (acc - x.ba) + gravity;
  y.p = x.p + x.v * dt + 0.5 * dt * dt * a;
  y.v = x.v + a * dt;
  y.R = x.R * exp3((gyro - x.bg) * dt);
  return y;
}

/// The nonlinear measurement model of foot i: s_i = Rᵀ (d_i − p), base frame.
template <int NF>
Vector3 measureFoot(const EkfState<NF>& x, int i) {
  return x.R.transpose() * (x.d[std::size_t(i)] - x.p);
}

/// Measurement covariance of a kinematic foot position: J Σ Jᵀ + σ_0² I with Σ = diag(σ_enc²)
/// (J = ∂s/∂q_enc, 3 × NJ, from estimation/foot_kinematics.hpp).
template <int NJ>
Matrix3 kinematicsCovariance(const Mat<3, NJ>& J, const std::type_identity_t<Vec<NJ>>& encoder_sigma, Scalar sigma0) {
  const Mat<3, NJ> JS = J * encoder_sigma.asDiagonal();
  Matrix3 Rs = JS * JS.transpose();
  Rs.diagonal().array() += sigma0 * sigma0;
  return Rs;
}

/// The EKF of Bloesch et al. 2013 with NF feet (point contacts at the sole centres).
///
///   BloeschEkf<2> ekf;  ekf.initialize(p0, R0);
///   every tick:  ekf.predict(reading.imu, dt);
///                for each foot i:  ekf.update(i, contact[i], s_i, J_i, encoder_sigma);
///                ekf.writeBase(q, v);   // the free-flyer segments for the controllers
template <int NF>
class BloeschEkf {
 public:
  using Layout = EkfLayout<NF>;
  using State = EkfState<NF>;
  static constexpr int kNumFeet = NF;
  static constexpr int N = Layout::N;
  using Cov = Mat<N, N>;

  explicit BloeschEkf(const EkfSettings& settings = {}) : settings_(settings) {}

  EkfSettings& settings() { return settings_; }
  const EkfSettings& settings() const { return settings_; }

  /// Starts the filter at base position p, orientation R (world ← base), velocity v, biases; the
  /// covariance from the settings' initial deviations. Every foot is re-anchored at its first
  /// contact. Returns InvalidInput (and stays uninitialised) on non-finite input.
  EstimatorStatus initialize(const Vector3& p, const Matrix3& R, const Vector3& v = Vector3::Zero(),
                             const Vector3& acc_bias = Vector3::Zero(), const Vector3& gyro_bias = Vector3::Zero());

  /// IMU prediction over dt (the reading's gyro and specific force, base frame). Non-finite IMU
  /// data or dt: InvalidInput, state kept; a finite dt of a skipped tick is added to the next
  /// prediction (up to max_dt), so a dropout does not lose time.
  EstimatorStatus predict(const hardware::ImuReading& imu, Scalar dt);

  /// Fuses the kinematic measurement s (base-to-sole-centre vector, base frame) of foot i with
  /// covariance Rs. contact = false: NoContact (the foot is re-anchored at its next contact).
  EstimatorStatus update(int i, bool contact, const Vector3& s, const Matrix3& Rs);

  /// As above with R_s = J Σ_enc Jᵀ + R_0 (J = ∂s/∂q_enc, σ_enc per encoder).
  template <int NJ>
  EstimatorStatus update(int i, bool contact, const Vector3& s, const Mat<3, NJ>& J,
                         const std::type_identity_t<Vec<NJ>>& encoder_sigma) {
    return update(i, contact, s, kinematicsCovariance(J, encoder_sigma, settings_.kinematics_noise));
  }

  /// F = ∂ξ⁺/∂ξ of predictState at the current state (the exact first-order Jacobian): identity
  /// plus F_pv = I dt, F_pθ = ½ dt² [g]×, F_vθ = dt [g]×, F_pba = −½ dt² R̂, F_vba = −dt R̂, and
  /// with G = −dt R̂⁺ Jr(w dt): F_θbg = G, F_pbg = [p̂⁺]× G, F_vbg = [v̂⁺]× G, F_dbg = [d̂_i]× G
  /// (u = f̃ − b̂_a, w = ω̃ − b̂_g, R̂⁺ = R̂ Exp(w dt); p̂⁺, v̂⁺ the predicted state). Only the bias
  /// columns depend on the state, and they are zero in the unobservable directions.
  Cov predictionJacobian(const Vector3& acc, const Vector3& gyro, Scalar dt) const {
    return predictionJacobianAt(gyro, dt, predictState(x_, acc, gyro, dt, settings_.gravity));
  }

  /// H = ∂s_i/∂ξ at the current state: −R̂ᵀ (p), R̂ᵀ (d_i); zero in θ (s_i does not change when
  /// the base, its velocity and the feet turn together).
  Mat<3, N> measurementJacobian(int i) const;

  // --- Results --------------------------------------------------------------------------------
  bool initialized() const { return initialized_; }
  const State& state() const { return x_; }
  const Cov& covariance() const { return P_; }
  const Vector3& position() const { return x_.p; }   ///< base origin, world
  const Vector3& velocity() const { return x_.v; }   ///< base origin velocity, world
  const Matrix3& rotation() const { return x_.R; }   ///< world ← base
  Quaternion quaternion() const { return Quaternion(x_.R).normalized(); }
  const Vector3& angularVelocity() const { return omega_; }  ///< ω̃ − b̂_g of the last prediction, base frame
  const Vector3& footPosition(int i) const { return x_.d[std::size_t(i)]; }
  /// The flat-ground prior's height, and whether it is set (the first lift-off after initialize()).
  Scalar groundHeight() const { return ground_z_; }
  bool groundHeightSet() const { return ground_set_; }
  EstimatorStatus footStatus(int i) const { return foot_[std::size_t(i)].status; }
  const Vector3& innovation(int i) const { return foot_[std::size_t(i)].innovation; }
  Scalar mahalanobis2(int i) const { return foot_[std::size_t(i)].mahalanobis2; }

  /// The free-flyer segments of a spwbc configuration / velocity (docs/conventions.md):
  /// q[0:7] = [p; quaternion x y z w], v[0:6] = [ω_body; v_body = R̂ᵀ v̂].
  template <int NQ, int NV>
  void writeBase(Vec<NQ>& q, Vec<NV>& v) const {
    static_assert(NQ >= 7 && NV >= 6, "floating-base configuration expected");
    q.template head<3>() = x_.p;
    q.template segment<4>(3) = quaternion().coeffs();
    v.template head<3>() = omega_;
    v.template segment<3>(3) = x_.R.transpose() * x_.v;
  }

 private:
  struct FootInfo {
    bool anchored = false;
    int rejections = 0;
    EstimatorStatus status = EstimatorStatus::NoContact;
    Vector3 innovation = Vector3::Zero();
    Scalar mahalanobis2 = 0;
  };

  void resetCovariance();

  /// F as above, with xn = predictState(x̂, f̃, ω̃, dt) already computed (predict() needs it too);
  /// f̃ enters F only through xn.
  Cov predictionJacobianAt(const Vector3& gyro, Scalar dt, const State& xn) const;

  /// chi-square(1) at 99.9 %: the gate of the flat-ground pseudo-measurement.
  static constexpr Scalar kGroundGate = 10.83;

  /// Q over dt: Q_pp = σ_a² dt³/3, Q_pv = σ_a² dt²/2, Q_vv = σ_a² dt; the gyro noise enters as the
  /// gyro bias does (F_xbg): σ_g² dt M Mᵀ with M = [[p̂]×; [v̂]×; I; [d̂_i]×; 0; 0]; the feet in
  /// contact Q_dd = R̂ diag(σ_d²) R̂ᵀ dt; the biases Q_b = σ_b² dt.
  void addProcessNoise(Scalar dt);

  /// Touchdown: d_i = p + R s (state augmentation). ξd_i = ξp + R̂ δs (the rotation part cancels
  /// in the invariant chart), so the foot's rows become those of p and its block P_pp + R̂ R_s R̂ᵀ.
  void anchor(int i, const Vector3& s, const Matrix3& Rs);

  /// The flat-ground pseudo-measurement of foot i: d_i,z = ground height, H = [(d̂_i × e_z)ᵀ (θ),
  /// e_zᵀ (d_i)] in the invariant chart.
  void updateGroundHeight(int i);

  /// Non-finite or exploding state / covariance: back to the last good state, the initial
  /// covariance, every foot re-anchored at its next contact.
  EstimatorStatus checkDivergence();

  EkfSettings settings_;
  State x_{}, good_{};
  Cov P_ = Cov::Identity();
  Vector3 omega_ = Vector3::Zero();
  Scalar pending_dt_ = 0;
  Scalar ground_z_ = 0;
  bool ground_set_ = false;
  bool initialized_ = false;
  std::array<FootInfo, std::size_t(NF)> foot_{};
};

// Out-of-class definitions: not implicitly inline, so an `extern template class BloeschEkf<NF>;`
// keeps every translation unit but one from compiling the filter's fixed-size products.

template <int NF>
EstimatorStatus BloeschEkf<NF>::initialize(const Vector3& p, const Matrix3& R, const Vector3& v, const Vector3& acc_bias,
                                           const Vector3& gyro_bias) {
  State x;
  x.p = p;
  x.v = v;
  x.R = R;
  x.ba = acc_bias;
  x.bg = gyro_bias;
  for (Vector3& di : x.d) di = p;
  if (!x.allFinite()) return EstimatorStatus::InvalidInput;
  x_ = x;
  good_ = x;
  resetCovariance();
  initialized_ = true;
  ground_set_ = false;
  pending_dt_ = 0;
  omega_ = Vector3::Zero();
  for (int i = 0; i < NF; ++i) foot_[std::size_t(i)] = FootInfo{};
  return EstimatorStatus::Ok;
}

template <int NF>
EstimatorStatus BloeschEkf<NF>::predict(const hardware::ImuReading& imu, Scalar dt) {
  if (!initialized_) return EstimatorStatus::NotInitialized;
  const bool dt_ok = std::isfinite(dt) && dt > 0;
  if (!imu.acc.allFinite() || !imu.gyro.allFinite() || !dt_ok) {
    if (dt_ok) pending_dt_ = std::min(pending_dt_ + dt, settings_.max_dt);
    return EstimatorStatus::InvalidInput;
  }
  const Scalar h = std::min(dt + pending_dt_, settings_.max_dt);
  pending_dt_ = 0;
  const State xn = predictState(x_, imu.acc, imu.gyro, h, settings_.gravity);
  const Cov F = predictionJacobianAt(imu.gyro, h, xn);
  x_ = xn;
  omega_ = imu.gyro - x_.bg;
  P_ = F * P_ * F.transpose();
  addProcessNoise(h);
  return checkDivergence();
}

template <int NF>
EstimatorStatus BloeschEkf<NF>::update(int i, bool contact, const Vector3& s, const Matrix3& Rs) {
  if (!initialized_) return EstimatorStatus::NotInitialized;
  if (i < 0 || i >= NF || !s.allFinite() || !Rs.allFinite()) return EstimatorStatus::InvalidInput;
  FootInfo& fi = foot_[std::size_t(i)];
  if (!contact) {
    if (fi.anchored && !ground_set_) {  // the first lift-off: the flat-ground prior's height
      ground_z_ = x_.d[std::size_t(i)].z();
      ground_set_ = true;
    }
    fi.anchored = false;
    fi.rejections = 0;
    return fi.status = EstimatorStatus::NoContact;
  }
  if (!fi.anchored || fi.rejections >= settings_.max_rejections) {
    anchor(i, s, Rs);
    return fi.status = EstimatorStatus::Anchored;
  }
  // Innovation y = s − ŝ and its covariance S = H P Hᵀ + R_s.
  const Mat<3, N> H = measurementJacobian(i);
  const Mat<N, 3> PHt = P_ * H.transpose();
  Matrix3 S = H * PHt + Rs;
  S = 0.5 * (S + S.transpose()).eval();
  const Vector3 y = s - measureFoot(x_, i);
  const Eigen::LLT<Matrix3> llt(S);
  if (llt.info() != Eigen::Success) return fi.status = EstimatorStatus::InvalidInput;
  const Vector3 Siy = llt.solve(y);
  fi.innovation = y;
  fi.mahalanobis2 = y.dot(Siy);
  if (!(fi.mahalanobis2 <= settings_.mahalanobis_gate)) {  // slip (or a bad reading): not fused
    ++fi.rejections;
    P_.template block<3, 3>(Layout::d(i), Layout::d(i)).diagonal().array() += settings_.slip_inflation;
    return fi.status = EstimatorStatus::RejectedOutlier;
  }
  fi.rejections = 0;
  // K = P Hᵀ S⁻¹, δx = K y, P ← P − K H P (symmetrised).
  const Mat<N, 3> K = llt.solve(PHt.transpose()).transpose();
  x_ = retract(x_, Vec<N>(K * y));
  P_.noalias() -= K * PHt.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  if (settings_.ground_height_noise > 0 && ground_set_) updateGroundHeight(i);
  const EstimatorStatus st = checkDivergence();
  return fi.status = st;
}

template <int NF>
typename BloeschEkf<NF>::Cov BloeschEkf<NF>::predictionJacobianAt(const Vector3& gyro, Scalar dt, const State& xn) const {
  using L = Layout;
  const Vector3 phi = (gyro - x_.bg) * dt;
  const Matrix3 G = -dt * xn.R * rightJacobian3(phi);
  const Matrix3 Sg = skew(settings_.gravity);
  Cov F = Cov::Identity();
  F.template block<3, 3>(L::P, L::V).diagonal().setConstant(dt);
  F.template block<3, 3>(L::P, L::TH) = 0.5 * dt * dt * Sg;
  F.template block<3, 3>(L::P, L::BA) = -0.5 * dt * dt * x_.R;
  F.template block<3, 3>(L::V, L::TH) = dt * Sg;
  F.template block<3, 3>(L::V, L::BA) = -dt * x_.R;
  F.template middleCols<3>(L::BG).noalias() = rotationColumns(xn) * G;  // θ: G; p, v, d_i: [·]× G
  F.template block<3, 3>(L::BG, L::BG).setIdentity();
  return F;
}

template <int NF>
Mat<3, BloeschEkf<NF>::N> BloeschEkf<NF>::measurementJacobian(int i) const {
  using L = Layout;
  Mat<3, N> H = Mat<3, N>::Zero();
  const Matrix3 Rt = x_.R.transpose();
  H.template block<3, 3>(0, L::P) = -Rt;
  H.template block<3, 3>(0, L::d(i)) = Rt;
  return H;
}

template <int NF>
void BloeschEkf<NF>::resetCovariance() {
  using L = Layout;
  const EkfSettings& s = settings_;
  P_.setZero();
  auto diag = [&](int k, const Vector3& sd) { P_.template block<3, 3>(k, k).diagonal() = sd.cwiseAbs2(); };
  diag(L::P, Vector3::Constant(s.init_position));
  diag(L::V, Vector3::Constant(s.init_velocity));
  diag(L::TH, Vector3(s.init_orientation, s.init_orientation, s.init_yaw));
  for (int i = 0; i < NF; ++i) diag(L::d(i), Vector3::Constant(s.init_position));
  diag(L::BA, Vector3::Constant(s.init_acc_bias));
  diag(L::BG, Vector3::Constant(s.init_gyro_bias));
  // The deviations are independent in the additive chart (δp, δv, δd, a tilt that turns about the
  // base, not about the world origin); in the invariant chart ξp = δp + [p̂]× δθ, ξv = δv + [v̂]× δθ,
  // ξd_i = δd_i + [d̂_i]× δθ, so P = T P_δ Tᵀ.
  Cov T = Cov::Identity();
  T.template middleCols<3>(L::TH) = rotationColumns(x_);
  P_ = (T * P_ * T.transpose()).eval();
}

template <int NF>
void BloeschEkf<NF>::addProcessNoise(Scalar dt) {
  using L = Layout;
  const EkfSettings& s = settings_;
  const Scalar qa = s.acc_noise * s.acc_noise;
  P_.template block<3, 3>(L::P, L::P).diagonal().array() += qa * dt * dt * dt / 3;
  P_.template block<3, 3>(L::P, L::V).diagonal().array() += qa * dt * dt / 2;
  P_.template block<3, 3>(L::V, L::P).diagonal().array() += qa * dt * dt / 2;
  P_.template block<3, 3>(L::V, L::V).diagonal().array() += qa * dt;
  const Mat<N, 3> M = rotationColumns(x_);
  P_.noalias() += (s.gyro_noise * s.gyro_noise * dt) * M * M.transpose();
  const Matrix3 Qd = x_.R * s.foot_noise.cwiseAbs2().asDiagonal() * x_.R.transpose() * dt;
  for (int i = 0; i < NF; ++i)
    if (foot_[std::size_t(i)].anchored) P_.template block<3, 3>(L::d(i), L::d(i)) += Qd;
  P_.template block<3, 3>(L::BA, L::BA).diagonal().array() += s.acc_bias_walk * s.acc_bias_walk * dt;
  P_.template block<3, 3>(L::BG, L::BG).diagonal().array() += s.gyro_bias_walk * s.gyro_bias_walk * dt;
}

template <int NF>
void BloeschEkf<NF>::anchor(int i, const Vector3& s, const Matrix3& Rs) {
  using L = Layout;
  const int k = L::d(i);
  const Vector3 Rsv = x_.R * s;
  x_.d[std::size_t(i)] = x_.p + Rsv;
  P_.template middleRows<3>(k).setZero();
  P_.template middleCols<3>(k).setZero();
  const Mat<3, N> TP = P_.template middleRows<3>(L::P);
  P_.template middleRows<3>(k) = TP;
  P_.template middleCols<3>(k) = TP.transpose();
  P_.template block<3, 3>(k, k) = TP.template middleCols<3>(L::P) + x_.R * Rs * x_.R.transpose();
  FootInfo& fi = foot_[std::size_t(i)];
  fi.anchored = true;
  fi.rejections = 0;
  fi.innovation.setZero();
  fi.mahalanobis2 = 0;
}

template <int NF>
void BloeschEkf<NF>::updateGroundHeight(int i) {
  using L = Layout;
  const Vector3& d = x_.d[std::size_t(i)];
  Vec<N> h = Vec<N>::Zero();
  h.template segment<3>(L::TH) = d.cross(Vector3::UnitZ());
  h[L::d(i) + 2] = 1;
  const Vec<N> Ph = P_ * h;
  const Scalar S = h.dot(Ph) + settings_.ground_height_noise * settings_.ground_height_noise;
  const Scalar y = ground_z_ - d.z();
  if (!(S > 0) || !(y * y <= kGroundGate * S)) return;  // off the plane (a kerb, a step): not fused
  const Vec<N> K = Ph / S;
  x_ = retract(x_, Vec<N>(K * y));
  P_.noalias() -= K * Ph.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

template <int NF>
EstimatorStatus BloeschEkf<NF>::checkDivergence() {
  const auto d = P_.diagonal();
  const bool ok = x_.allFinite() && P_.allFinite() && (d.array() >= 0).all() &&
                  d.maxCoeff() <= settings_.max_variance && x_.v.norm() <= settings_.max_speed;
  if (ok) {
    good_ = x_;
    return EstimatorStatus::Ok;
  }
  x_ = good_;
  resetCovariance();
  omega_.setZero();
  for (FootInfo& fi : foot_) fi.anchored = false;
  return EstimatorStatus::Diverged;
}

}  // namespace spwbc::estimation
