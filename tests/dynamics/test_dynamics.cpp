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

// The CRBA's run-time backward pass (Tree::parent_v walk, the free-flyer root block) on trees unlike
// the biped: a fixed root with fixed bodies inside and at a leaf, several roots, a free flyer
// beside a second root (no root block), a free flyer with fixed children (root block), a 31-body
// chain. Random placements (every other one rotated), axes and inertias. Against H = Σ_b J_bᵀ I_b J_b
// with the body Jacobians of getBodyJacobian and Inertia::matrix() (no CRBA recursion, no inertia
// transform), exactly symmetric, and the structural zeros (DoFs on different branches) never
// written; computeAllTerms' H and C + g against crba and rnea.
namespace {
template <class T>
void randomTreeModel(Model<T>& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < T::NB; ++i) {
    SE3 P;
    P.p = 0.3 * Vector3(u(rng), u(rng), u(rng));
    if (i % 2) P.R = exp3(3.0 * Vector3(u(rng), u(rng), u(rng)).normalized() * u(rng));
    Matrix3 A;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) A(r, c) = u(rng);
    const Matrix3 Ic = 0.1 * A * A.transpose() + 0.01 * Matrix3::Identity();
    m.setJoint(i, P, Vector3(u(rng), u(rng), u(rng)).normalized(),
               Inertia::FromMassComInertia(1.0 + 0.5 * u(rng), 0.2 * Vector3(u(rng), u(rng), u(rng)), Ic));
  }
  staticFor<T::NB>([&](auto I) {  // axis-typed joints keep their type's axis
    if constexpr (AxisAlignedJoint<typename T::template JointAt<I>>) m.axis[std::size_t(I)] = T::template JointAt<I>::unitAxis();
  });
}
template <class T>
Scalar crbaOnTreeWorstError(const char* name) {
  constexpr int NV = T::NV;
  std::mt19937 rng(kSeed + 31);
  Model<T> m;
  randomTreeModel(m, rng);
  static Data<T> d, dj, dr, da;
  WorstError e(std::string("crba vs sum of J_b' I_b J_b, ") + name);
  int zeros_written = 0, asymmetric = 0;
  for (int t = 0; t < 20; ++t) {
    Vec<T::NQ> q;
    randomConfiguration(m, rng, q);
    const Vec<NV> v = randomVector<NV>(rng, 2.0);
    auto related = [](int r, int c) {
      const int br = T::bodyOfV(r), bc = T::bodyOfV(c);
      return T::supports(br, bc) || T::supports(bc, br);
    };
    for (int r = 0; r < NV; ++r)
      for (int c = 0; c < NV; ++c) d.M(r, c) = related(r, c) ? 1e300 : 0.0;  // sentinels
    const Mat<NV, NV> H = crba(m, d, q);
    Mat<NV, NV> Href = Mat<NV, NV>::Zero();
    computeJointJacobians(m, dj, q);
    for (int b = 0; b < T::NB; ++b) {
      Mat<6, NV> Jb;
      getBodyJacobian(m, dj, b, ReferenceFrame::Local, Jb);
      Href += Jb.transpose() * m.inertia[std::size_t(b)].matrix() * Jb;
    }
    for (int r = 0; r < NV; ++r)
      for (int c = 0; c < NV; ++c) {
        if (!related(r, c) && H(r, c) != 0.0) ++zeros_written;
        if (H(r, c) != H(c, r)) ++asymmetric;
      }
    e.add(relError(H, Href));
    computeAllTerms(m, da, q, v);
    e.add(relError(da.M, Href));
    e.add(relError(da.nle, nonLinearEffects(m, dr, q, v)));
  }
  EXPECT_EQ(zeros_written, 0) << name;
  EXPECT_EQ(asymmetric, 0) << name;
  return e.value();
}
}  // namespace

TEST(Dynamics, CrbaOnOtherTreeShapes) {
  using FixedRoot = Tree<Link<JointFixed, -1>, Link<JointRevolute, 0>, Link<JointSpherical, 1, Actuation::Passive>,
                         Link<JointFixed, 2>, Link<JointRevoluteX, 3>, Link<JointRevolute, 0>, Link<JointFixed, 5>>;
  using MultiRoot = Tree<Link<JointRevolute, -1>, Link<JointSpherical, 0, Actuation::Passive>, Link<JointRevoluteY, -1>,
                         Link<JointRevolute, 2>, Link<JointFixed, -1>, Link<JointRevolute, 4>,
                         Link<JointSpherical, -1, Actuation::Passive>>;
  using FreeFlyerBesideARoot = Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>, Link<JointRevolute, 0>,
                                    Link<JointRevoluteZ, -1>, Link<JointSpherical, 2, Actuation::Passive>, Link<JointRevolute, 1>>;
  using FreeFlyerFixedChildren =
      Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>, Link<JointFixed, 0>, Link<JointRevolute, 1>,
           Link<JointSpherical, 2, Actuation::Passive>, Link<JointRevoluteY, 0>, Link<JointFixed, 4>, Link<JointRevolute, 5>,
           Link<JointFixed, 1>, Link<JointSpherical, 7, Actuation::Passive>, Link<JointFixed, 0>>;
  static_assert(!detail::freeFlyerRootBlock<FreeFlyerBesideARoot>() && detail::freeFlyerRootBlock<FreeFlyerFixedChildren>());
  using Chain = Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>, Link<JointRevolute, 0>, Link<JointSpherical, 1>,
                     Link<JointRevoluteX, 2>, Link<JointRevolute, 3>, Link<JointSpherical, 4>, Link<JointRevoluteX, 5>,
                     Link<JointRevolute, 6>, Link<JointSpherical, 7>, Link<JointRevoluteX, 8>, Link<JointRevolute, 9>,
                     Link<JointSpherical, 10>, Link<JointRevoluteX, 11>, Link<JointRevolute, 12>, Link<JointSpherical, 13>,
                     Link<JointRevoluteX, 14>, Link<JointRevolute, 15>, Link<JointSpherical, 16>, Link<JointRevoluteX, 17>,
                     Link<JointRevolute, 18>, Link<JointSpherical, 19>, Link<JointRevoluteX, 20>, Link<JointRevolute, 21>,
                     Link<JointSpherical, 22>, Link<JointRevoluteX, 23>, Link<JointRevolute, 24>, Link<JointSpherical, 25>,
                     Link<JointRevoluteX, 26>, Link<JointRevolute, 27>, Link<JointSpherical, 28>, Link<JointRevoluteX, 29>>;
  const Scalar worst = std::max({crbaOnTreeWorstError<FixedRoot>("fixed root"), crbaOnTreeWorstError<MultiRoot>("several roots"),
                                 crbaOnTreeWorstError<FreeFlyerBesideARoot>("free flyer beside a root"),
                                 crbaOnTreeWorstError<FreeFlyerFixedChildren>("free flyer, fixed children"),
                                 crbaOnTreeWorstError<Chain>("31-body chain")});
  // Measured 2026-12-22: 3.2e-16 (several roots) to 3.3e-15 (the chain), relative; bound ~10x.
  EXPECT_LE(worst, 3e-14);
}
