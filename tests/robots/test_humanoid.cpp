// The humanoid reference robot (robots/humanoid.hpp, humanoid_loops.hpp): sizes, loop closure and
// ranks, the bent-knee standing configuration, and the loop solvers on the 5-row / rank-2
// parallelogram-knee closure. References we did not write: the parallelogram's unit transmission
// (knee = motor = -coupler, plane geometry), the closed-form 2RSS-1U ankle (Ankle2RSS1UClosedForm,
// which uses neither the tree nor the loop code), and the SVD of the loop Jacobian.
#include <Eigen/SVD>
#include <cstring>

#include "random_state.hpp"
#include "spwbc/algorithms/center_of_mass.hpp"
#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/robots/humanoid_loops.hpp"

namespace spwbc::robots {
namespace {
using test::WorstError;
using B = HumanoidBodies;
using T = HumanoidTree;
constexpr int iq(int body) { return T::idx_q[std::size_t(body)]; }
constexpr int iv(int body) { return T::idx_v[std::size_t(body)]; }

struct Humanoid : ::testing::Test {
  HumanoidModel model = makeHumanoidModel();
  HumanoidData data;
  HumanoidLoopData ld;
  HumanoidLoopModel loops = makeHumanoidLoopModel(model, data, ld);
  HumanoidGeometry geo = humanoidGeometry();
  Vec<T::NQ> stance;
  void SetUp() override { ASSERT_TRUE(humanoidStandingConfiguration(model, loops, data, ld, stance).ok()); }
  Scalar phiMax(const Vec<T::NQ>& q) {
    forwardKinematics(model, data, q);
    computeLoopResidual(model, data, loops, ld);
    return ld.phi.cwiseAbs().maxCoeff();
  }
  /// |closed-form ankle motor angles - solved ones| of side s at q.
  Scalar ankleError(const Vec<T::NQ>& q, int s) const {
    const Ankle2RSS1UClosedForm cf(geo.ankle[s]);
    Ankle2RSS1UClosedForm::Vec2 th;
    if (!cf.motorAngles(q[iq(B::ankle_pitch[s])], q[iq(B::ankle_roll[s])], th)) return 1e9;
    return std::max(std::abs(th[0] - q[iq(B::motor_a[s])]), std::abs(th[1] - q[iq(B::motor_b[s])]));
  }
  /// Parallelogram: knee = motor, coupler (relative to the crank) = -motor.
  static Scalar kneeError(const Vec<T::NQ>& q, int s) {
    const Scalar m = q[iq(B::knee_motor[s])];
    return std::max(std::abs(q[iq(B::knee[s])] - m), std::abs(q[iq(B::knee_coupler[s])] + m));
  }
};

TEST_F(Humanoid, SizesMassAndNames) {
  EXPECT_EQ(HumanoidLoops::NC, 22);
  EXPECT_NEAR(model.totalMass(), 60.0, 0.5);  // ~60 kg like the biped (sum: 60.02 kg)
  Scalar arm = 0;
  for (int b = B::shoulder_pitch[0]; b <= B::elbow[0]; ++b) arm += model.inertia[std::size_t(b)].m;
  EXPECT_NEAR(arm, 2.5, 1e-12);
  for (int i = 0; i < T::NB; ++i) EXPECT_EQ(model.bodyId(kHumanoidNames[i]), i) << kHumanoidNames[i];
  EXPECT_EQ(model.bodyId("l_knee_motor"), B::knee_motor[0]);
  EXPECT_EQ(model.bodyId("r_ankle_roll"), B::foot[1]);
  EXPECT_EQ(model.bodyId("r_elbow"), B::hand[1]);
  // the knee is passive serial, its motor actuated parallel
  EXPECT_EQ(T::actuations[std::size_t(B::knee[0])], Actuation::Passive);
  EXPECT_EQ(T::mechanisms[std::size_t(B::knee_motor[1])], Mechanism::Parallel);
  EXPECT_GT(model.effortLimit[iv(B::knee_motor[0])], 0);
  EXPECT_EQ(model.effortLimit[iv(B::knee[0])], 0);
}

TEST_F(Humanoid, NeutralClosesAllLoopsAndRecordsTheStructuralRank) {
  EXPECT_LT(phiMax(humanoidNeutralConfiguration()), 1e-15);  // closed by construction (measured 0 / 1e-17)
  EXPECT_EQ(loops.rank_forward, kHumanoidLoopRank);
  EXPECT_EQ(loops.rank_inverse, kHumanoidLoopRank);
  // The same ranks at the stance (not a special configuration of the neutral pose).
  HumanoidLoopModel lm2 = loops;
  initializeLoopModel(model, data, lm2, ld, stance);
  EXPECT_EQ(lm2.rank_forward, 16);
  EXPECT_EQ(lm2.rank_inverse, 16);
}

TEST_F(Humanoid, KneeClosureHasFiveRowsOfRankTwo) {
  computeJointJacobians(model, data, stance);
  computeLoopJacobian(model, data, loops, ld);
  for (int s = 0; s < 2; ++s) {
    const int r0 = HumanoidLoops::row[std::size_t(3 * s)];
    ASSERT_EQ(HumanoidLoops::ncs[std::size_t(3 * s)], 5);
    Eigen::MatrixXd A(5, 3);  // knee, motor, coupler columns
    A.col(0) = ld.J.block<5, 1>(r0, iv(B::knee[s]));
    A.col(1) = ld.J.block<5, 1>(r0, iv(B::knee_motor[s]));
    A.col(2) = ld.J.block<5, 1>(r0, iv(B::knee_coupler[s]));
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
    const auto sv = svd.singularValues();
    std::printf("[ info     ] knee %d singular values %.3e %.3e %.3e\n", s, sv[0], sv[1], sv[2]);
    EXPECT_GT(sv[1], 0.1 * sv[0]);    // two independent rows (measured sv1/sv0 = 0.58)
    EXPECT_LT(sv[2], 1e-15 * sv[0]);  // planar: no third (measured 2e-34, i.e. exactly 0 in double)
  }
}

TEST_F(Humanoid, StandingConfigurationIsClosedWithLevelSoles) {
  EXPECT_LT(phiMax(stance), 1e-12);  // solver tolerance
  forwardKinematics(model, data, stance);
  WorstError wz("stance: |sole vertex z| [m]"), wr("stance: |R_foot - I|");
  for (int s = 0; s < 2; ++s) {
    const SE3& M = data.oMi[std::size_t(B::foot[s])];
    wr.add((M.R - Matrix3::Identity()).cwiseAbs().maxCoeff());
    for (const Vector3& p : geo.foot_vertices) wz.add(std::abs(M.actPoint(p).z()));
    EXPECT_LT(kneeError(stance, s), 1e-13);   // measured 0 (the warm start is exact) and 1.4e-15
    EXPECT_LT(ankleError(stance, s), 1e-13);
    std::printf("[ info     ] stance side %d: knee error %.1e, ankle error %.1e\n", s, kneeError(stance, s), ankleError(stance, s));
    EXPECT_NEAR(stance[iq(B::knee[s])], 0.6, 1e-15);
  }
  // Exact in the serial angles (hip -a, knee 2a, ankle -a): measured 6e-17 and 6e-17.
  EXPECT_LT(wz.value(), 1e-15);
  EXPECT_LT(wr.value(), 1e-15);
  // The centre of mass over the middle of the support polygon (the soles span x ∈ [-0.08, 0.14]
  // from the ankles, y between the feet).
  const Vector3 com = centerOfMass(model, data, stance);
  const Scalar ankle_x = data.oMi[std::size_t(B::foot[0])].p.x();
  std::printf("[ info     ] stance: CoM (%.4f, %.4f, %.4f), ankle x %.4f, pelvis z %.4f\n", com.x(), com.y(), com.z(),
              ankle_x, stance[2]);
  EXPECT_GT(com.x() - ankle_x, -0.03);
  EXPECT_LT(com.x() - ankle_x, 0.09);
  EXPECT_NEAR(com.y(), 0.0, 1e-12);  // left-right symmetric
  EXPECT_GT(stance[2], 0.8);     // bent knees: the pelvis below the straight-leg height (1.02 m)
  EXPECT_LT(stance[2], bipedGeometry().standing_height - 0.03);
  // hands: below the shoulders, in front of them (elbow flexed), outside the hips
  for (int s = 0; s < 2; ++s) {
    const Vector3 h = data.oMi[std::size_t(B::hand[s])].actPoint(geo.hand[s]);
    EXPECT_GT(h.x(), 0.05);
    EXPECT_LT(h.z(), stance[2] + 0.2);
    EXPECT_GT((s == 0 ? 1 : -1) * h.y(), 0.2);
  }
}

TEST_F(Humanoid, ForwardPositionAndVelocityFromMotors) {
  std::mt19937 rng(test::kSeed);
  std::uniform_real_distribution<Scalar> u(-0.3, 0.3);
  WorstError wp("forward: phi after solve"), wk("forward: knee vs parallelogram"), wa("forward: ankle vs closed form");
  WorstError wv("forward velocity: |J_l v|"), wkv("forward velocity: knee rate - motor rate");
  for (int n = 0; n < 100; ++n) {
    Vec<T::NQ> q = stance;
    for (int s = 0; s < 2; ++s)
      for (int b : {B::knee_motor[s], B::motor_a[s], B::motor_b[s]}) q[iq(b)] += u(rng);
    const LoopSolverResult r = solveForwardPosition(model, data, loops, ld, q);
    ASSERT_TRUE(r.ok()) << n << " " << to_string(r.status);
    wp.add(phiMax(q));
    for (int s = 0; s < 2; ++s) {
      wk.add(kneeError(q, s));
      wa.add(ankleError(q, s));
    }
    Vec<T::NV> v = test::randomVector<T::NV>(rng, 1.0);
    ASSERT_TRUE(solveForwardVelocity(model, data, loops, ld, q, v).ok()) << n;
    wv.add((ld.J * v).cwiseAbs().maxCoeff());
    for (int s = 0; s < 2; ++s) wkv.add(std::abs(v[iv(B::knee[s])] - v[iv(B::knee_motor[s])]));
  }
  EXPECT_LT(wp.value(), 1e-12);   // the solver's tolerance (measured 6e-13)
  EXPECT_LT(wk.value(), 4e-12);   // measured 3.9e-13
  EXPECT_LT(wa.value(), 2e-10);   // measured 1.5e-11 (angles from a 1e-12 residual)
  EXPECT_LT(wv.value(), 1e-13);   // measured 9.5e-15
  EXPECT_LT(wkv.value(), 2e-12);  // measured 1.6e-13
}

TEST_F(Humanoid, InversePositionFromSerialTargets) {
  std::mt19937 rng(test::kSeed + 1);
  std::uniform_real_distribution<Scalar> knee(0.2, 1.6), pitch(-0.6, 0.3), roll(-0.3, 0.3);
  WorstError wp("inverse: phi after solve"), wk("inverse: knee vs parallelogram"), wa("inverse: ankle vs closed form");
  for (int n = 0; n < 100; ++n) {
    Vec<T::NQ> q = stance;
    for (int s = 0; s < 2; ++s) {
      q[iq(B::knee[s])] = knee(rng);
      q[iq(B::ankle_pitch[s])] = pitch(rng);
      q[iq(B::ankle_roll[s])] = roll(rng);
    }
    const Vec<T::NQ> target = q;
    const LoopSolverResult r = solveInversePosition(model, data, loops, ld, q);
    ASSERT_TRUE(r.ok()) << n << " " << to_string(r.status);
    wp.add(phiMax(q));
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(q[iq(B::knee[s])], target[iq(B::knee[s])]);  // serial targets untouched
      wk.add(kneeError(q, s));
      wa.add(ankleError(q, s));
    }
  }
  EXPECT_LT(wp.value(), 1e-12);  // the solver's tolerance (measured 8.9e-13)
  EXPECT_LT(wk.value(), 2e-10);  // measured 2.2e-11
  EXPECT_LT(wa.value(), 2e-11);  // measured 1.5e-12
}

}  // namespace
}  // namespace spwbc::robots
