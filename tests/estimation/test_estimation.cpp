// The floating-base EKF (spwbc/estimation): its Jacobians against central finite differences of
// the nonlinear models, the kinematic foot measurement through the loops against finite
// differences of the forward position solver, and the filter on a synthetic run (analytic motion,
// IMU from its analytic derivatives with noise and biases): convergence, a slipping foot, sensor
// dropouts (NaN) and a divergence, each with the status the filter reports.
#include <gtest/gtest.h>

#include <spwbc/estimation/estimation.hpp>
#include <spwbc/robots/biped_stance.hpp>

#include <limits>

#include "estimation_fixture.hpp"
#include "random_state.hpp"
#include "test_utils.hpp"

namespace spwbc::estimation {
namespace {

using Ekf = BloeschEkf<2>;
using L = Ekf::Layout;
constexpr Scalar kNaN = std::numeric_limits<Scalar>::quiet_NaN();
constexpr Scalar kDeg = 180.0 / 3.14159265358979323846;

EkfState<2> randomState(std::mt19937& rng) {
  EkfState<2> x;
  x.p = test::randomVector<3>(rng, 1.0);
  x.v = test::randomVector<3>(rng, 1.0);
  x.R = exp3(test::randomVector<3>(rng, 2.0));
  for (auto& d : x.d) d = x.p + test::randomVector<3>(rng, 0.8);
  x.ba = test::randomVector<3>(rng, 0.3);
  x.bg = test::randomVector<3>(rng, 0.3);
  return x;
}

// An EKF whose state is x (initialize, then both feet anchored at x.d by measurements s = measureFoot).
void setState(Ekf& ekf, const EkfState<2>& x) {
  ekf.initialize(x.p, x.R, x.v, x.ba, x.bg);
  for (int i = 0; i < 2; ++i) ekf.update(i, true, measureFoot(x, i), Matrix3::Identity() * 1e-6);
}

TEST(EstimationJacobians, RightJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(test::kSeed);
  test::WorstError worst("Jr(phi) vs FD of Log(Exp(phi)^T Exp(phi + d))");
  for (int n = 0; n < 100; ++n) {
    const Vector3 phi = test::randomVector<3>(rng, n < 10 ? 1e-5 : 2.5);
    Matrix3 fd;
    const Scalar h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Vector3 e = Vector3::Unit(k) * h;
      fd.col(k) = (log3(exp3(phi).transpose() * exp3(phi + e)) - log3(exp3(phi).transpose() * exp3(phi - e))) / (2 * h);
    }
    worst.add((rightJacobian3(phi) - fd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst.value(), 1e-8);  // measured 5e-10 (FD truncation / rounding at h = 1e-6)
}

// F of predict() against central differences of predictState in the error coordinates:
// F_fd(:, k) = [f(x ⊞ h e_k) ⊟ f(x) − f(x ⊞ −h e_k) ⊟ f(x)] / 2h.
TEST(EstimationJacobians, PredictionJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(test::kSeed);
  test::WorstError worst("prediction F vs FD (max abs entry)");
  for (int n = 0; n < 200; ++n) {
    const EkfState<2> x = randomState(rng);
    const Vector3 acc = test::randomVector<3>(rng, 20.0), gyro = test::randomVector<3>(rng, 5.0);
    const Scalar dt = n % 2 ? 1e-3 : 0.05;
    Ekf ekf;
    setState(ekf, x);
    const Mat<L::N, L::N> F = ekf.predictionJacobian(acc, gyro, dt);
    const Vector3 g = ekf.settings().gravity;
    const EkfState<2> fx = predictState(x, acc, gyro, dt, g);
    Mat<L::N, L::N> fd;
    const Scalar h = 1e-6;
    for (int k = 0; k < L::N; ++k) {
      const Vec<L::N> e = Vec<L::N>::Unit(k) * h;
      fd.col(k) = (difference(fx, predictState(retract(x, e), acc, gyro, dt, g)) -
                   difference(fx, predictState(retract(x, Vec<L::N>(-e)), acc, gyro, dt, g))) /
                  (2 * h);
    }
    worst.add((F - fd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst.value(), 1e-8);  // measured 5e-10
}

TEST(EstimationJacobians, MeasurementJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(test::kSeed + 1);
  test::WorstError worst("measurement H vs FD (max abs entry)");
  for (int n = 0; n < 200; ++n) {
    const EkfState<2> x = randomState(rng);
    Ekf ekf;
    setState(ekf, x);
    for (int i = 0; i < 2; ++i) {
      const Mat<3, L::N> H = ekf.measurementJacobian(i);
      Mat<3, L::N> fd;
      const Scalar h = 1e-6;
      for (int k = 0; k < L::N; ++k) {
        const Vec<L::N> e = Vec<L::N>::Unit(k) * h;
        fd.col(k) = (measureFoot(retract(x, e), i) - measureFoot(retract(x, Vec<L::N>(-e)), i)) / (2 * h);
      }
      worst.add((H - fd).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst.value(), 1e-8);  // measured 2e-10
}

// The foot measurement of the reference biped through its ankle loops: s against the sole centre
// of forwardKinematics, and ∂s/∂q_enc against central differences that re-solve the loops
// (hardware::updateState's forward position solver, eq. 7) for each perturbed encoder.
TEST(EstimationFootKinematics, JacobianThroughTheLoopsMatchesFiniteDifferences) {
  using robots::BipedTree;
  using LS = robots::BipedLoops;
  constexpr int NA = BipedTree::NV_ACTUATED;
  const auto model = robots::makeBipedModel();
  const auto lm = robots::makeBipedLoopModel(model);
  static robots::BipedData data;
  static robots::BipedLoopData ld;
  static FootKinematicsData<LS> kd;
  Vec<39> q0;
  ASSERT_TRUE(robots::bipedCrouchedConfiguration(model, lm, q0));
  const auto geo = robots::bipedGeometry();
  Vector3 sole = Vector3::Zero();
  for (const auto& x : geo.foot_vertices) sole += 0.25 * x;
  const std::array<int, 2> bodies{robots::BipedBodies::foot[0], robots::BipedBodies::foot[1]};
  const std::array<Vector3, 2> points{sole, sole};
  auto measure = [&](Vec<39>& q, std::array<Vector3, 2>& s) {
    const LoopSolverResult r = solveForwardPosition(model, data, lm, ld, q);
    forwardKinematics(model, data, q);
    for (int i = 0; i < 2; ++i)
      s[std::size_t(i)] = data.oMi[0].actInv(data.oMi[std::size_t(bodies[std::size_t(i)])]).actPoint(sole);
    return r.ok();
  };
  std::mt19937 rng(test::kSeed);
  test::WorstError worst_s("s vs forwardKinematics [m]"), worst_J("ds/dq_enc vs FD through the loops (rel.)");
  for (int n = 0; n < 40; ++n) {
    Vec<39> q = q0;
    q.head<3>() = test::randomVector<3>(rng, 1.0);  // the base must not matter
    q.segment<4>(3) = Quaternion(exp3(test::randomVector<3>(rng, 1.0))).coeffs();
    const Vec<NA> dqa = test::randomVector<NA>(rng, 0.15);
    for (int j = 0; j < NA; ++j) q[hardware::actuated_q<BipedTree>[std::size_t(j)]] += dqa[j];
    std::array<Vector3, 2> s_fk;
    ASSERT_TRUE(measure(q, s_fk));
    std::array<Vector3, 2> s;
    std::array<Mat<3, NA>, 2> J;
    ASSERT_EQ(footKinematics(model, data, lm, ld, q, bodies, points, kd, s, J), EstimatorStatus::Ok);
    for (int i = 0; i < 2; ++i) worst_s.add((s[std::size_t(i)] - s_fk[std::size_t(i)]).norm());
    std::array<Mat<3, NA>, 2> fd;
    const Scalar h = 1e-6;
    for (int j = 0; j < NA; ++j) {
      const int iq = hardware::actuated_q<BipedTree>[std::size_t(j)];
      Vec<39> qp = q, qm = q;
      qp[iq] += h;
      qm[iq] -= h;
      std::array<Vector3, 2> sp, sm;
      ASSERT_TRUE(measure(qp, sp));
      ASSERT_TRUE(measure(qm, sm));
      for (int i = 0; i < 2; ++i) fd[std::size_t(i)].col(j) = (sp[std::size_t(i)] - sm[std::size_t(i)]) / (2 * h);
    }
    for (int i = 0; i < 2; ++i) worst_J.add(test::relError(J[std::size_t(i)], fd[std::size_t(i)]));
    // Each foot depends on its own leg's encoders only.
    EXPECT_EQ(J[0].rightCols<6>().cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(J[1].leftCols<6>().cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_LT(worst_s.value(), 1e-12);  // measured 2e-16: the same point
  EXPECT_LT(worst_J.value(), 1e-6);   // measured 3e-9 (FD of a solve converged to 1e-12)
}

TEST(EstimationFootKinematics, NonFiniteConfigurationIsInvalidInput) {
  using LS = robots::BipedLoops;
  const auto model = robots::makeBipedModel();
  const auto lm = robots::makeBipedLoopModel(model);
  static robots::BipedData data;
  static robots::BipedLoopData ld;
  static FootKinematicsData<LS> kd;
  Vec<39> q = robots::bipedStandingConfiguration();
  q[10] = kNaN;
  std::array<Vector3, 2> s{Vector3::Zero(), Vector3::Zero()};
  std::array<Mat<3, 12>, 2> J{};
  EXPECT_EQ(footKinematics(model, data, lm, ld, q, std::array<int, 2>{6, 16},
                           std::array<Vector3, 2>{Vector3::Zero(), Vector3::Zero()}, kd, s, J),
            EstimatorStatus::InvalidInput);
  EXPECT_TRUE(s[0].isZero());
}

// ------------------------------------------------------------------------------------------------
// Synthetic runs.

struct RunErrors {
  Scalar v_rmse = 0, tilt_rmse = 0, z_rmse = 0;  // over [t_eval, T]
  Scalar v_max = 0, tilt_max = 0, z_max = 0;     // over [t_eval, T]
  Scalar xy_drift = 0, yaw_drift = 0;            // at T
  Vector3 ba_err = Vector3::Zero(), bg_err = Vector3::Zero();
  int n = 0;
};

// Runs the filter on `run` for T seconds at 1 kHz. hook(k, t, imu, feet, s, contact) may corrupt the
// inputs (slip, dropouts); record(k, t, status) sees the statuses. Initial errors: 0.1 m/s, 2 deg.
template <class Hook, class Record>
RunErrors simulate(test::SyntheticRun& run, Ekf& ekf, Scalar T, Scalar t_eval, Hook hook, Record record) {
  const Scalar dt = 1e-3;
  ekf.initialize(run.position(0), exp3(Vector3(0.03, -0.02, 0.0)) * run.rotation(0),
                 run.velocity(0) + Vector3(0.1, -0.05, 0.05));
  std::array<Vector3, 2> feet = run.feet;
  RunErrors e;
  const long n = long(std::lround(T / dt));
  for (long k = 0; k < n; ++k) {
    const Scalar t = k * dt, t1 = t + dt;
    hardware::ImuReading imu = run.imu(t, dt);
    std::array<bool, 2> contact{true, true};
    std::array<Vector3, 2> s;
    hook(k, t1, imu, feet, s, contact, /*before_measure=*/true);
    for (int i = 0; i < 2; ++i) s[std::size_t(i)] = run.kinematics(i, t1, feet[std::size_t(i)]);
    hook(k, t1, imu, feet, s, contact, false);
    const EstimatorStatus sp = ekf.predict(imu, dt);
    std::array<EstimatorStatus, 2> su{};
    for (int i = 0; i < 2; ++i)
      su[std::size_t(i)] = ekf.update(i, contact[std::size_t(i)], s[std::size_t(i)],
                                      Matrix3::Identity() * (run.kin_sigma * run.kin_sigma));
    record(k, t1, sp, su);
    if (t1 >= t_eval - 1e-9) {
      const Scalar ev = (ekf.velocity() - run.velocity(t1)).norm();
      const Scalar et = test::tiltError(ekf.rotation(), run.rotation(t1));
      const Scalar ez = std::abs(ekf.position().z() - run.position(t1).z());
      e.v_rmse += ev * ev;
      e.tilt_rmse += et * et;
      e.z_rmse += ez * ez;
      e.v_max = std::max(e.v_max, ev);
      e.tilt_max = std::max(e.tilt_max, et);
      e.z_max = std::max(e.z_max, ez);
      ++e.n;
    }
  }
  e.v_rmse = std::sqrt(e.v_rmse / std::max(1, e.n));
  e.tilt_rmse = std::sqrt(e.tilt_rmse / std::max(1, e.n));
  e.z_rmse = std::sqrt(e.z_rmse / std::max(1, e.n));
  e.xy_drift = (ekf.position() - run.position(T)).head<2>().norm();
  const Matrix3 dR = ekf.rotation() * run.rotation(T).transpose();
  e.yaw_drift = std::abs(std::atan2(dR(1, 0), dR(0, 0)));
  e.ba_err = ekf.state().ba - run.acc_bias;
  e.bg_err = ekf.state().bg - run.gyro_bias;
  return e;
}

auto noHook = [](long, Scalar, hardware::ImuReading&, std::array<Vector3, 2>&, std::array<Vector3, 2>&,
                 std::array<bool, 2>&, bool) {};
auto noRecord = [](long, Scalar, EstimatorStatus, const std::array<EstimatorStatus, 2>&) {};

void print(const char* what, const RunErrors& e) {
  std::printf("[ %-9s] v RMSE %.4f m/s (max %.4f), roll/pitch RMSE %.3f deg (max %.3f), z RMSE %.2f mm (max %.2f), "
              "xy drift %.2f mm, yaw drift %.3f deg, |ba err| %.4f, |bg err| %.5f\n",
              what, e.v_rmse, e.v_max, e.tilt_rmse * kDeg, e.tilt_max * kDeg, e.z_rmse * 1e3, e.z_max * 1e3,
              e.xy_drift * 1e3, e.yaw_drift * kDeg, e.ba_err.norm(), e.bg_err.norm());
}

EkfSettings syntheticSettings(const test::SyntheticRun& run) {
  EkfSettings s;
  s.acc_noise = run.acc_sigma * std::sqrt(1e-3);   // per-sample σ at 1 kHz → density
  s.gyro_noise = run.gyro_sigma * std::sqrt(1e-3);
  s.foot_noise = Vector3::Constant(1e-4);          // the feet do not move
  return s;
}

// Convergence from a wrong velocity, tilt and zero biases to the analytic truth, with the
// unobservable directions (x, y, yaw) only drifting slowly.
TEST(EstimationSynthetic, ConvergesToTheTruth) {
  test::SyntheticRun run;
  Ekf ekf(syntheticSettings(run));
  int not_ok = 0, rejected = 0, updates = 0;
  const RunErrors e = simulate(run, ekf, 20.0, 5.0, noHook,
                               [&](long, Scalar, EstimatorStatus sp, const std::array<EstimatorStatus, 2>& su) {
                                 not_ok += sp != EstimatorStatus::Ok;
                                 for (auto s : su) {
                                   ++updates;
                                   rejected += s == EstimatorStatus::RejectedOutlier;
                                   not_ok += s != EstimatorStatus::Ok && s != EstimatorStatus::Anchored &&
                                             s != EstimatorStatus::RejectedOutlier;
                                 }
                               });
  print("converged", e);
  EXPECT_EQ(not_ok, 0);
  // Consistency: with a consistent filter the 99.9 % gate rejects 0.1 % of the innovations
  // (measured 50 of 40000 = 0.125 %); an over-confident covariance would reject far more.
  std::printf("rejected %d of %d innovations\n", rejected, updates);
  EXPECT_LT(rejected, updates / 200);
  // Measured (seed 20250101) over [5, 20] s: v RMSE 1.6e-3 m/s, tilt RMSE 0.076 deg, z RMSE
  // 0.66 mm, |bg err| 1.5e-4 rad/s, |ba err| 0.012 m/s², xy drift 0.4 mm, yaw drift 0.11 deg.
  EXPECT_LT(e.v_rmse, 0.01);
  EXPECT_LT(e.tilt_rmse * kDeg, 0.3);
  EXPECT_LT(e.z_rmse, 3e-3);
  EXPECT_LT(e.bg_err.norm(), 1e-3);   // the gyro bias is observable when the base rotates
  EXPECT_LT(e.ba_err.norm(), 0.05);   // the accelerometer bias too (the base tilts and yaws)
  EXPECT_LT(e.xy_drift, 0.01);        // unobservable: only the kinematic noise makes it drift
  EXPECT_LT(e.yaw_drift * kDeg, 1.0);
}

// A foot slips 3 cm in 10 ms while the contact flag stays set: the innovation gate rejects it
// (RejectedOutlier) and inflates the foot's covariance, and the base estimate is not corrupted.
// Without the gate (reference run) the same slip corrupts the velocity.
TEST(EstimationSynthetic, SlippingFootIsRejected) {
  const Scalar t_slip = 8.0;
  auto slip = [&](long, Scalar t, hardware::ImuReading&, std::array<Vector3, 2>& feet, std::array<Vector3, 2>&,
                  std::array<bool, 2>&, bool before) {
    if (before && t > t_slip && t <= t_slip + 0.01 + 1e-9) feet[1].x() += 0.003;  // 3 m/s for 10 ms
  };
  test::SyntheticRun run;
  Ekf ekf(syntheticSettings(run));
  int rejected = 0;
  const RunErrors e = simulate(run, ekf, 12.0, t_slip, slip,
                               [&](long, Scalar t, EstimatorStatus, const std::array<EstimatorStatus, 2>& su) {
                                 rejected += t > t_slip && t < t_slip + 0.02 && su[1] == EstimatorStatus::RejectedOutlier;
                               });
  print("slip", e);
  // The slip's innovations are rejected (measured 3 of its 10 ticks); after each rejection the
  // inflated foot covariance lets the next innovation move the foot state, not the base, so the
  // foot state follows the foot to where it now stands.
  EXPECT_GE(rejected, 2);
  const Vector3 new_foot = run.feet[1] + Vector3(0.03, 0, 0);
  EXPECT_LT((ekf.footPosition(1) - new_foot).norm(), 5e-3);  // incl. the xy drift
  // Over the 4 s from the slip on: measured v max 0.0035 m/s, tilt max 0.13 deg, z max 0.8 mm.
  EXPECT_LT(e.v_max, 0.02);
  EXPECT_LT(e.tilt_max * kDeg, 0.5);
  EXPECT_LT(e.z_max, 5e-3);

  // Reference: no gate (every innovation fused).
  test::SyntheticRun run2;
  EkfSettings s2 = syntheticSettings(run2);
  s2.mahalanobis_gate = std::numeric_limits<Scalar>::infinity();
  Ekf ekf2(s2);
  const RunErrors e2 = simulate(run2, ekf2, 12.0, t_slip, slip, noRecord);
  print("no gate", e2);
  EXPECT_GT(e2.v_max, 5 * e.v_max);  // measured 0.075 vs 0.0035 m/s
}

// Stepping in place: the feet take turns in the air (0.1 s every 0.4 s) and touch down where they
// were, and for 30 ms after each touchdown the kinematics read the sole 5 mm low (a foot that lands
// on its heel edge before it rolls flat). Each re-anchoring then inherits a height error, and the
// height (observable only relative to the contact points) walks away; the flat-ground prior
// (EkfSettings::ground_height_noise) measures every stance foot at the height of the first foot
// that lifted off (at 1 s) and keeps it. The reference run without the prior must drift, or the test proves nothing.
TEST(EstimationSynthetic, GroundPriorKeepsTheHeightWhileStepping) {
  auto stepping = [](long, Scalar t, hardware::ImuReading&, std::array<Vector3, 2>&, std::array<Vector3, 2>& s,
                     std::array<bool, 2>& contact, bool before) {
    if (before || t < 1.0) return;
    for (int i = 0; i < 2; ++i) {
      const Scalar phase = std::fmod(t - 1.0 + 0.2 * i, 0.4);  // foot i in the air for phase < 0.1
      contact[std::size_t(i)] = phase >= 0.1;
      if (phase >= 0.1 && phase < 0.13) s[std::size_t(i)].z() -= 5e-3;
    }
  };
  auto run_with = [&](Scalar ground_sigma) {
    test::SyntheticRun run;
    EkfSettings es = syntheticSettings(run);
    es.ground_height_noise = ground_sigma;
    Ekf ekf(es);
    const RunErrors e = simulate(run, ekf, 20.0, 1.0, stepping, noRecord);
    return std::pair{e, ekf.position().z() - run.position(20.0).z()};
  };
  const auto [without, dz_without] = run_with(0.0);
  const auto [with, dz_with] = run_with(5e-3);
  print("no prior", without);
  print("prior", with);
  std::printf("height error at 20 s: %.2f mm without the prior, %.2f mm with it\n", 1e3 * dz_without, 1e3 * dz_with);
  // Measured over [1, 20] s: height RMSE 1.13 mm (max 2.13) without the prior, 0.27 mm (max 0.75)
  // with it; the error at 20 s −0.78 / 0.20 mm. Velocity and tilt as in the converged run.
  EXPECT_GT(without.z_rmse, 3 * with.z_rmse);
  EXPECT_LT(with.z_rmse, 1e-3);
  EXPECT_LT(std::abs(dz_with), 1e-3);
  EXPECT_LT(with.tilt_rmse * kDeg, 0.3);
  EXPECT_LT(with.v_rmse, 0.01);
}

// Dropouts: 20 ms of NaN IMU readings (predict: InvalidInput, state kept, the time is caught up at
// the next valid reading) and 50 ms of NaN kinematics (update: InvalidInput). The estimate stays
// finite and is back within the converged bounds afterwards.
TEST(EstimationSynthetic, NaNDropoutsAreSkippedAndRecovered) {
  auto dropout = [&](long k, Scalar, hardware::ImuReading& imu, std::array<Vector3, 2>&, std::array<Vector3, 2>& s,
                     std::array<bool, 2>&, bool before) {
    if (before) return;
    if (k >= 6000 && k < 6020) imu.acc.x() = kNaN;
    if (k >= 7000 && k < 7050) s[0].y() = kNaN;
  };
  test::SyntheticRun run;
  Ekf ekf(syntheticSettings(run));
  int invalid_predict = 0, invalid_update = 0, nonfinite = 0;
  Scalar v_err_after = 0;
  const RunErrors e = simulate(run, ekf, 10.0, 6.0, dropout,
                               [&](long k, Scalar t, EstimatorStatus sp, const std::array<EstimatorStatus, 2>& su) {
                                 invalid_predict += sp == EstimatorStatus::InvalidInput;
                                 invalid_update += su[0] == EstimatorStatus::InvalidInput;
                                 nonfinite += !ekf.state().allFinite() || !ekf.covariance().allFinite();
                                 if (k == 6020)
                                   v_err_after = (ekf.velocity() - run.velocity(t)).norm();
                               });
  print("dropout", e);
  EXPECT_EQ(invalid_predict, 20);
  EXPECT_EQ(invalid_update, 50);
  EXPECT_EQ(nonfinite, 0);
  // The tick after the IMU dropout (the 20 ms caught up in one step): measured 0.004 m/s.
  EXPECT_LT(v_err_after, 0.03);
  // Over [6, 10] s: measured v max 0.012 m/s, tilt max 0.03 deg.
  EXPECT_LT(e.v_max, 0.05);
  EXPECT_LT(e.tilt_max * kDeg, 0.3);
}

// A finite but absurd accelerometer sample (1e200 m/s²) overflows the state: Diverged, the state
// goes back to the last good one, the covariance to the initial one, the feet re-anchor; the
// filter then converges again.
TEST(EstimationSynthetic, DivergenceResetsAndRecovers) {
  auto spike = [&](long k, Scalar, hardware::ImuReading& imu, std::array<Vector3, 2>&, std::array<Vector3, 2>&,
                   std::array<bool, 2>&, bool before) {
    if (!before && k == 5000) imu.acc.z() = 1e200;
  };
  test::SyntheticRun run;
  Ekf ekf(syntheticSettings(run));
  int diverged = 0, anchored = 0, nonfinite = 0;
  Vector3 p_before = Vector3::Zero(), p_at = Vector3::Zero();
  const RunErrors e = simulate(run, ekf, 15.0, 10.0, spike,
                               [&](long k, Scalar, EstimatorStatus sp, const std::array<EstimatorStatus, 2>& su) {
                                 if (k == 4999) p_before = ekf.position();
                                 if (k == 5000) p_at = ekf.position();
                                 diverged += sp == EstimatorStatus::Diverged;
                                 if (k == 5000) anchored = (su[0] == EstimatorStatus::Anchored) + (su[1] == EstimatorStatus::Anchored);
                                 nonfinite += !ekf.state().allFinite();
                               });
  print("diverged", e);
  EXPECT_EQ(diverged, 1);
  EXPECT_EQ(anchored, 2);
  EXPECT_EQ(nonfinite, 0);
  EXPECT_LT((p_at - p_before).norm(), 1e-3);  // restored to the last good state (one tick earlier)
  EXPECT_LT(e.v_rmse, 0.01);                   // converged again (measured 1.7e-3 m/s)
  EXPECT_LT(e.tilt_rmse * kDeg, 0.5);           // measured 0.12 deg (biases re-learnt from the reset)
}

TEST(EstimationStatus, UninitialisedAndBadArguments) {
  Ekf ekf;
  hardware::ImuReading imu;
  EXPECT_EQ(ekf.predict(imu, 1e-3), EstimatorStatus::NotInitialized);
  EXPECT_EQ(ekf.update(0, true, Vector3::Zero(), Matrix3::Identity()), EstimatorStatus::NotInitialized);
  EXPECT_EQ(ekf.initialize(Vector3(kNaN, 0, 0), Matrix3::Identity()), EstimatorStatus::InvalidInput);
  EXPECT_FALSE(ekf.initialized());
  ASSERT_EQ(ekf.initialize(Vector3::Zero(), Matrix3::Identity()), EstimatorStatus::Ok);
  EXPECT_EQ(ekf.predict(imu, -1e-3), EstimatorStatus::InvalidInput);
  EXPECT_EQ(ekf.predict(imu, kNaN), EstimatorStatus::InvalidInput);
  EXPECT_EQ(ekf.update(2, true, Vector3::Zero(), Matrix3::Identity()), EstimatorStatus::InvalidInput);
  EXPECT_EQ(ekf.update(0, false, Vector3::Zero(), Matrix3::Identity()), EstimatorStatus::NoContact);
  EXPECT_EQ(ekf.update(0, true, Vector3(0, 0, -0.9), Matrix3::Identity() * 1e-6), EstimatorStatus::Anchored);
  EXPECT_EQ(ekf.update(0, true, Vector3(0, 0, -0.9), Matrix3::Identity() * 1e-6), EstimatorStatus::Ok);
  EXPECT_STREQ(to_string(EstimatorStatus::RejectedOutlier), "rejected-outlier");
  // writeBase: the free-flyer segments in spwbc's conventions.
  Vec<39> q = Vec<39>::Zero();
  Vec<34> v = Vec<34>::Zero();
  ekf.writeBase(q, v);
  EXPECT_DOUBLE_EQ(q[6], 1.0);
  EXPECT_TRUE(v.head<6>().isZero());
}

TEST(EstimationContact, HysteresisAndDebounce) {
  ContactDetector<2> c;  // on 60 N, off 30 N, 10 ticks
  for (int k = 0; k < 9; ++k) EXPECT_FALSE(c.update({100.0, 0.0})[0]);
  EXPECT_TRUE(c.update({100.0, 0.0})[0]);   // 10th tick above `on`
  EXPECT_FALSE(c.contact[1]);
  EXPECT_TRUE(c.update({40.0, 0.0})[0]);    // between off and on: stays in contact
  EXPECT_FALSE(c.update({kNaN, 0.0})[0]);   // non-finite: no force
  EXPECT_FALSE(c.update({100.0, 0.0})[0]);  // debounce again
}

// The sole rotation gate against rotations built outside it (exp3 of known angles): a sole turning
// at a constant rate is still below max_rate and not above it (±2 % of the threshold, far above
// roundoff: the compared angles are 0.0588 and 0.0612 rad against 0.06); a single 0.01 rad slap
// is seen for exactly W ticks (the window it stays in); the first W ticks are still whatever
// happens; NaN orientations are not still; reset forgets.
TEST(EstimationRollGate, MeanRateOverTheWindowAgainstTheThreshold) {
  constexpr Scalar dt = 1e-3;
  auto turning = [&](Scalar rate, int ticks, SoleRotationGate<2>& g) {
    int not_still = 0, not_still_other = 0;
    for (int k = 0; k < ticks; ++k) {
      const auto& st = g.update({exp3(Vector3(rate * k * dt, 0, 0)), Matrix3::Identity()}, dt);
      not_still += !st[0];
      not_still_other += !st[1];
      if (k < 10) EXPECT_TRUE(st[0]) << "no history yet at tick " << k;
    }
    EXPECT_EQ(not_still_other, 0);  // the other sole does not move
    return not_still;
  };
  SoleRotationGate<2> slow, fast;  // W = 10, max_rate 0.6 rad/s: 0.06 rad over the window
  EXPECT_EQ(turning(0.588, 200, slow), 0);
  EXPECT_EQ(turning(0.612, 200, fast), 190);  // every tick once the ring is full

  SoleRotationGate<2> g;
  for (int k = 0; k < 30; ++k) EXPECT_TRUE(g.update({Matrix3::Identity(), Matrix3::Identity()}, dt)[0]);
  const Matrix3 slapped = exp3(Vector3(0, 0.01, 0));  // 10 rad/s over one tick, 1 rad/s over the window
  int seen = 0;
  for (int k = 0; k < 30; ++k) seen += !g.update({slapped, Matrix3::Identity()}, dt)[0];
  EXPECT_EQ(seen, 10);

  const Matrix3 I = Matrix3::Identity();
  Matrix3 bad = I;
  bad(0, 0) = std::numeric_limits<Scalar>::quiet_NaN();
  g.reset();
  for (int k = 0; k < 10; ++k) g.update({I, I}, dt);
  EXPECT_FALSE(g.update({bad, I}, dt)[0]);                     // a NaN angle is not "slow"
  for (int k = 0; k < 9; ++k) EXPECT_TRUE(g.update({I, I}, dt)[0]) << k;  // compared with identities
  EXPECT_FALSE(g.update({I, I}, dt)[0]);                       // compared with the NaN one
  g.reset();
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(g.update({exp3(Vector3(0.5 * k, 0, 0)), Matrix3::Identity()}, dt)[0]);
  EXPECT_FALSE(g.update({exp3(Vector3(5.0, 0, 0)), Matrix3::Identity()}, dt)[0]);
}

}  // namespace
}  // namespace spwbc::estimation
