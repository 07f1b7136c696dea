// RNEA, CRBA and gravity against independent references: the analytic double pendulum, the
// potential energy (g = ∂V/∂q by FD), the power balance vᵀ(C + g) = dE/dt along q̇ = v, and the
// RNEA/CRBA identity τ(v̇) − τ(0) = H v̇.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "random_state.hpp"
#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped.hpp"

using namespace spwbc;
using namespace spwbc::test;
using robots::BipedTree;
using Q = Vec<BipedTree::NQ>;
using V = Vec<BipedTree::NV>;

namespace {
Scalar potentialEnergy(const robots::BipedModel& m, robots::BipedData& d, const Q& q) {
  const Vector3 c = centerOfMass(m, d, q);
  return -m.totalMass() * m.gravity.dot(c);
}
Scalar kineticEnergy(const robots::BipedModel& m, robots::BipedData& d, const Q& q, const V& v) {
  forwardKinematics(m, d, q, v);
  Scalar T = 0;
  for (int b = 0; b < 21; ++b) T += 0.5 * d.v[std::size_t(b)].dot(m.inertia[std::size_t(b)] * d.v[std::size_t(b)]);
  return T;
}
}  // namespace

TEST(Dynamics, RneaEqualsCrbaTimesAccelerationPlusNle) {
  const auto model = robots::makeBipedModel();
  robots::BipedData data;
  std::mt19937 rng(kSeed);
  WorstError e("tau(a) - nle - H a"), e_sym("H - Hᵀ"), e_g("g vs rnea(q,0,0)");
  for (int k = 0; k < 100; ++k) {
    Q q;
    randomConfiguration(model, rng, q);
    const V v = randomVector<34>(rng, 2.0), a = randomVector<34>(rng, 5.0);
    const V tau = rnea(model, data, q, v, a);
    const V nle = nonLinearEffects(model, data, q, v);
    const auto& H = crba(model, data, q);
    e.add((tau - nle - H * a).norm() / std::max(1.0, tau.norm()));
    e_sym.add((H - H.transpose()).norm());
    const Eigen::SelfAdjointEigenSolver<Mat<34, 34>> eig(H);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    const V g = computeGeneralizedGravity(model, data, q);
    e_g.add((g - rnea(model, data, q, V::Zero(), V::Zero())).norm());
  }
  EXPECT_LT(e.value(), 1e-12);
  EXPECT_EQ(e_sym.value(), 0.0);
  EXPECT_LT(e_g.value(), 1e-12);
}

TEST(Dynamics, GravityIsTheGradientOfPotentialEnergy) {
  const auto model = robots::makeBipedModel();
  robots::BipedData data;
  std::mt19937 rng(kSeed);
  WorstError e("g(q) vs FD of potential energy");
  const Scalar h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    Q q;
    randomConfiguration(model, rng, q);
    const V g = computeGeneralizedGravity(model, data, q);
    V fd;
    for (int i = 0; i < 34; ++i) {
      const V dv = V::Unit(i) * h;
      Q qp, qm;
      integrate(model, q, dv, qp);
      integrate(model, q, V(-dv), qm);
      fd[i] = (potentialEnergy(model, data, qp) - potentialEnergy(model, data, qm)) / (2 * h);
    }
    e.add((g - fd).norm() / std::max(1.0, fd.norm()));
  }
  EXPECT_LT(e.value(), 1e-7);
}

TEST(Dynamics, KineticEnergyAndPowerBalance) {
  // ½ vᵀHv = Σ ½ v_iᵀ I_i v_i, and along q̇ = v with v̇ = 0: vᵀ(C + g) = d/dt (T + V).
  const auto model = robots::makeBipedModel();
  robots::BipedData data;
  std::mt19937 rng(kSeed);
  WorstError e_T("½vᵀHv vs body kinetic energies"), e_P("vᵀ(C+g) vs dE/dt (FD)");
  const Scalar h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    Q q;
    randomConfiguration(model, rng, q);
    const V v = randomVector<34>(rng, 2.0);
    const Scalar T = kineticEnergy(model, data, q, v);
    const auto& H = crba(model, data, q);
    e_T.add(std::abs(0.5 * v.dot(H * v) - T) / std::max(1.0, T));
    const Scalar P = v.dot(nonLinearEffects(model, data, q, v));
    const Q qp = flow(model, q, v, h), qm = flow(model, q, v, -h);
    const Scalar dE = (kineticEnergy(model, data, qp, v) + potentialEnergy(model, data, qp) -
                       kineticEnergy(model, data, qm, v) - potentialEnergy(model, data, qm)) / (2 * h);
    e_P.add(std::abs(P - dE) / std::max(1.0, std::abs(P)));
  }
  EXPECT_LT(e_T.value(), 1e-12);
  EXPECT_LT(e_P.value(), 1e-7);
}

// ---------------------------------------------------------------------------------------------
// Analytic double pendulum: two links rotating about world y, hanging along -z, link i with mass
// m_i, CoM at distance c_i, inertia I_i about its CoM (y axis). Textbook closed form:
//   H11 = I1 + I2 + m1 c1² + m2 (l1² + c2² + 2 l1 c2 cos q2),  H12 = I2 + m2 (c2² + l1 c2 cos q2),
//   H22 = I2 + m2 c2²
//   C1 = -m2 l1 c2 sin q2 (2 q̇1 q̇2 + q̇2²),  C2 = m2 l1 c2 sin q2 q̇1²
//   g1 = g (m1 c1 sin q1 + m2 (l1 sin q1 + c2 sin(q1+q2))),  g2 = g m2 c2 sin(q1+q2)
using PendulumTree = Tree<Link<JointRevolute, -1>, Link<JointRevolute, 0>>;
// The same with link 2's mass split off onto a welded (JointFixed) child body.
using PendulumFixedTree = Tree<Link<JointRevolute, -1>, Link<JointRevolute, 0>, Link<JointFixed, 1>>;

namespace {
constexpr Scalar m1 = 1.3, m2 = 0.8, l1 = 0.7, c1 = 0.35, c2 = 0.4, I1 = 0.05, I2 = 0.03, grav = 9.81;
Inertia rod(Scalar m, Scalar c, Scalar I) { return Inertia::FromMassComInertia(m, Vector3(0, 0, -c), Vector3(I, I, I).asDiagonal()); }
}  // namespace

TEST(Dynamics, DoublePendulumClosedForm) {
  Model<PendulumTree> model;
  model.axis = {Vector3::UnitY(), Vector3::UnitY()};
  model.jointPlacement[1] = SE3(Matrix3::Identity(), Vector3(0, 0, -l1));
  model.inertia = {rod(m1, c1, I1), rod(m2, c2, I2)};
  Data<PendulumTree> data;

  // The welded variant: link 2 as 0.5 m2 at its joint plus a fixed child carrying the rest, so
  // that the total equals the plain pendulum's link 2.
  Model<PendulumFixedTree> mf;
  mf.axis = {Vector3::UnitY(), Vector3::UnitY(), Vector3::UnitZ()};
  mf.jointPlacement[1] = model.jointPlacement[1];
  mf.jointPlacement[2] = SE3(exp3(Vector3(0.3, -0.2, 0.5)), Vector3(0.0, 0.0, -2 * c2));
  const Inertia half = Inertia::FromMassComInertia(0.5 * m2, Vector3::Zero(), Vector3(I2, I2, I2).asDiagonal() * 0.5);
  mf.inertia = {rod(m1, c1, I1), half, Inertia()};
  // rest = rod(m2) - half, expressed in the welded child's frame
  Inertia rest = rod(m2, c2, I2);
  rest.m -= half.m;
  rest.h -= half.h;
  rest.I -= half.I;
  mf.inertia[2] = rest.transformed(mf.jointPlacement[2].inverse());
  Data<PendulumFixedTree> df;

  std::mt19937 rng(kSeed);
  WorstError eH("double pendulum H vs closed form"), eC("double pendulum C+g vs closed form"),
      eF("welded (JointFixed) body vs merged inertia");
  for (int k = 0; k < 200; ++k) {
    const Vec<2> q = randomVector<2>(rng, 3.0), v = randomVector<2>(rng, 3.0), a = randomVector<2>(rng, 3.0);
    const Scalar cq2 = std::cos(q[1]), sq2 = std::sin(q[1]);
    Mat<2, 2> H;
    H(0, 0) = I1 + I2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * cq2);
    H(0, 1) = H(1, 0) = I2 + m2 * (c2 * c2 + l1 * c2 * cq2);
    H(1, 1) = I2 + m2 * c2 * c2;
    Vec<2> Cg;
    Cg[0] = -m2 * l1 * c2 * sq2 * (2 * v[0] * v[1] + v[1] * v[1]) +
            grav * (m1 * c1 * std::sin(q[0]) + m2 * (l1 * std::sin(q[0]) + c2 * std::sin(q[0] + q[1])));
    Cg[1] = m2 * l1 * c2 * sq2 * v[0] * v[0] + grav * m2 * c2 * std::sin(q[0] + q[1]);
    eH.add((crba(model, data, q) - H).norm());
    eC.add((nonLinearEffects(model, data, q, v) - Cg).norm());
    eC.add((rnea(model, data, q, v, a) - (H * a + Cg)).norm());
    eF.add((crba(mf, df, q) - H).norm() + (rnea(mf, df, q, v, a) - (H * a + Cg)).norm());
  }
  EXPECT_LT(eH.value(), 1e-13);
  EXPECT_LT(eC.value(), 1e-12);
  EXPECT_LT(eF.value(), 1e-12);
}
