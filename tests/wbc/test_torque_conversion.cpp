// Eq. 10 (series-parallel torque conversion) and the NTPE / CPE metrics of Table III.
#include <gtest/gtest.h>

#include "spwbc/wbc/torque_conversion.hpp"
#include "wbc_fixture.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_torque_conversion {

using namespace spwbc;
using namespace spwbc::test;
using namespace spwbc::robots;

namespace {
using Conv = wbc::TorqueConversion<BipedTree, BipedLoops::NC>;

/// A closed ankle motion: pitch/roll sinusoids through SPIK at the position, velocity and
/// acceleration levels (accelerations by central differences of the SPIK velocities).
struct AnkleTrajectory {
  WbcFixture& f;
  Vec<39> q0;
  explicit AnkleTrajectory(WbcFixture& fx) : f(fx) { bipedCrouchedConfiguration(f.model, f.loops, q0); }
  bool at(Scalar t, Vec<39>& q, Vec<34>& v) {
    const Scalar w = 2 * 3.14159265358979 * 1.5;
    q = q0;
    v.setZero();
    Scalar p[2], r[2];
    for (int s = 0; s < 2; ++s) {
      p[s] = q0[BipedAnkleIndex::q_pitch(s)] + 0.35 * std::sin(w * t + s);
      r[s] = 0.2 * std::sin(2 * w * t + s);
    }
    if (!solveBipedAnkleIK(f.model, f.data, f.loops, f.ld, q, p, r).ok()) return false;
    for (int s = 0; s < 2; ++s) {
      v[BipedAnkleIndex::v_pitch(s)] = 0.35 * w * std::cos(w * t + s);
      v[BipedAnkleIndex::v_roll(s)] = 0.4 * w * std::cos(2 * w * t + s);
    }
    return solveInverseVelocity(f.model, f.data, f.loops, f.ld, q, v).ok();
  }
};
}  // namespace

TEST(TorqueConversion, FullConversionReproducesConstrainedInverseDynamics) {
  static WbcFixture f;
  static Conv conv;
  const auto pm = wbc::mechanismModel(f.model);
  static BipedData dpm;
  AnkleTrajectory traj(f);
  const Vec<12> lim = Vec<12>::Constant(1e4);
  WorstError e("eq. 10: H v̇ + C + g - Sᵀτ - J_lᵀλ at the joints");
  for (int k = 0; k < 30; ++k) {
    const Scalar t = 0.013 * k, h = 1e-6;
    Vec<39> q, qp, qm;
    Vec<34> v, vp, vm;
    ASSERT_TRUE(traj.at(t, q, v) && traj.at(t + h, qp, vp) && traj.at(t - h, qm, vm));
    const Vec<34> a = (vp - vm) / (2 * h);
    // demands: the serial bodies' inverse dynamics at the serial joints, τ^d = (rnea − rnea_pm)
    const Vec<34> full = rnea(f.model, f.data, q, v, a);
    const Vec<34> mech = rnea(pm, dpm, q, v, a);
    Vec<34> u = full - mech;
    for (int kk : BipedTree::parallel_v) u[kk] = 0;  // no demands at the mechanism's own joints
    u += mech;                                        // full dynamics (H_pm v̇ + C_pm + g_pm)
    computeJointJacobians(f.model, f.data, q);
    computeLoopJacobian(f.model, f.data, f.loops, f.ld);
    ASSERT_EQ(conv.solve(u, f.ld.J, -lim, lim), qp::QpStatus::Optimal);
    Vec<34> r = full - f.ld.J.transpose() * conv.lambda;
    for (int i = 0; i < 12; ++i) r[BipedTree::actuated_v[std::size_t(i)]] -= conv.tau[i];
    e.add(r.tail<28>().norm() / std::max(1.0, full.tail<28>().norm()));
  }
  EXPECT_LT(e.value(), 1e-6);
}

TEST(TorqueConversion, NtpeAndCpeAreSmallForLightRodsAndGrowWithRodMass) {
  static WbcFixture f;
  static Conv conv;
  AnkleTrajectory traj(f);
  const Vec<12> lim = Vec<12>::Constant(1e4);
  Scalar ntpe[2] = {0, 0}, cpe[2] = {0, 0};
  for (int heavy = 0; heavy < 2; ++heavy) {
    BipedModel m = f.model;
    if (heavy)
      for (int b : {7, 8, 9, 10, 17, 18, 19, 20}) {
        auto& Y = m.inertia[std::size_t(b)];
        Y.m *= 20; Y.h *= 20; Y.I *= 20;
      }
    const auto pm = wbc::mechanismModel(m);
    static BipedData d1, d2;
    wbc::ModelErrorMetrics<12> metrics;
    for (int k = 0; k < 200; ++k) {
      const Scalar t = 0.01 * k, h = 1e-6;
      Vec<39> q, qp, qm;
      Vec<34> v, vp, vm;
      ASSERT_TRUE(traj.at(t, q, v) && traj.at(t + h, qp, vp) && traj.at(t - h, qm, vm));
      const Vec<34> a = (vp - vm) / (2 * h);
      const Vec<34> full = rnea(m, d1, q, v, a);
      const Vec<34> mech = rnea(pm, d2, q, v, a);
      const Vec<34> mech_simpl = nonLinearEffects(pm, d2, q, v);
      Vec<34> taud = full - mech;
      for (int kk : BipedTree::parallel_v) taud[kk] = 0;
      computeJointJacobians(m, d1, q);
      computeLoopJacobian(m, d1, f.loops, f.ld);
      Vec<12> tf, ts, rates;
      ASSERT_EQ(conv.solve(Vec<34>(taud + mech), f.ld.J, -lim, lim), qp::QpStatus::Optimal);
      tf = conv.tau;
      ASSERT_EQ(conv.solve(Vec<34>(taud + mech_simpl), f.ld.J, -lim, lim), qp::QpStatus::Optimal);
      ts = conv.tau;
      for (int i = 0; i < 12; ++i) rates[i] = v[BipedTree::actuated_v[std::size_t(i)]];
      metrics.add(tf, ts, rates);
    }
    ntpe[heavy] = metrics.ntpe();
    cpe[heavy] = metrics.cpe();
    std::printf("[ table3   ] ankle sinusoid 1.5 Hz, rods and cranks x%d: NTPE %.3f %%, CPE %.3f %%\n", heavy ? 20 : 1,
                ntpe[heavy], cpe[heavy]);
  }
  EXPECT_LT(ntpe[0], 5.0);
  EXPECT_GT(ntpe[1], 5 * ntpe[0]);
  EXPECT_GT(cpe[1], cpe[0]);
}
}  // namespace test_torque_conversion
