// Loop constraints φ, J_l, γ against central finite differences (independent of the analytic
// derivatives): φ̇ = J_l v along q0 ⊕ t v, and d/dt (J_l v) = J_l v̇ - γ along exact curves.
#include <gtest/gtest.h>

#include <random>

#include "loop_test_models.hpp"
#include "spwbc/robots/biped_loops.hpp"
#include "test_utils.hpp"

namespace spwbc {
namespace {

using test::Curve;
using test::WorstError;

template <class LS>
struct Evaluator {
  using Tree = typename LS::Tree;
  const Model<Tree>& model;
  const LoopModel<LS>& lm;
  Data<Tree> data;
  LoopData<LS> ld;
  Vec<LS::NC> phi(const Vec<Tree::NQ>& q) {
    forwardKinematics(model, data, q);
    computeLoopResidual(model, data, lm, ld);
    return ld.phi;
  }
  Mat<LS::NC, LS::NV> J(const Vec<Tree::NQ>& q) {
    computeJointJacobians(model, data, q);
    computeLoopJacobian(model, data, lm, ld);
    return ld.J;
  }
  Vec<LS::NC> gamma(const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v) {
    computeBiasAccelerations(model, data, q, v);
    computeLoopBias(model, data, lm, ld);
    return ld.gamma;
  }
};

/// Worst errors of φ̇ = J_l v (rows [r0, r1)) and of d/dt(J_l v) = J_l v̇ - γ at q0 for random v.
template <class LS, class URBG>
void checkAt(Evaluator<LS>& ev, const Vec<LS::NQ>& q0, URBG& rng, WorstError& wPhi, WorstError& wGamma, int r0,
             int r1, bool checkPhi = true) {
  using Tree = typename LS::Tree;
  std::normal_distribution<Scalar> n01(0, 1);
  Curve<Tree> cv;
  cv.q0 = q0;
  for (int k = 0; k < Tree::NV; ++k) {
    cv.v0[k] = n01(rng);
    cv.c[k] = n01(rng);
  }
  const Scalar h = 1e-6;
  Vec<Tree::NQ> qp, qm;
  Vec<Tree::NV> vp, vm;
  if (checkPhi) {
    integrate(ev.model, q0, Vec<Tree::NV>(h * cv.v0), qp);
    integrate(ev.model, q0, Vec<Tree::NV>(-h * cv.v0), qm);
    const Vec<LS::NC> fd = (ev.phi(qp) - ev.phi(qm)) / (2 * h);
    const Vec<LS::NC> an = ev.J(q0) * cv.v0;
    wPhi.add((fd - an).segment(r0, r1 - r0).cwiseAbs().maxCoeff() / std::max(1.0, an.cwiseAbs().maxCoeff()));
  }
  const Scalar h2 = 1e-5;
  cv.at(ev.model, h2, qp, vp);
  cv.at(ev.model, -h2, qm, vm);
  const Vec<LS::NC> dJv = (ev.J(qp) * vp - ev.J(qm) * vm) / (2 * h2);
  const Vec<LS::NC> an = ev.J(q0) * cv.acceleration0() - ev.gamma(q0, cv.v0);
  wGamma.add((dJv - an).cwiseAbs().maxCoeff() / std::max(1.0, an.cwiseAbs().maxCoeff()));
}

TEST(LoopSet, IndexTablesOfTheBiped) {
  using namespace robots;
  using LS = BipedLoops;
  static_assert(LS::NC == 12 && LS::NL == 4);
  EXPECT_EQ(LS::row[0], 0);
  EXPECT_EQ(LS::row[3], 9);
  // Forward unknowns: pitch, roll, rod_a (3), rod_b (3) per leg; inverse: motor_a, rod_a, motor_b, rod_b.
  const int iv_pitch = BipedTree::idx_v[5], iv_motor_a = BipedTree::idx_v[7];
  EXPECT_EQ(LS::forward_v[0], iv_pitch);
  EXPECT_EQ(LS::inverse_v[0], iv_motor_a);
  for (int k : LS::forward_v) EXPECT_EQ(BipedTree::actuations[std::size_t(BipedTree::bodyOfV(k))], Actuation::Passive);
  for (int k : LS::inverse_v) EXPECT_EQ(BipedTree::mechanisms[std::size_t(BipedTree::bodyOfV(k))], Mechanism::Parallel);
  for (int k = 0; k < 6; ++k) EXPECT_FALSE(LS::in_loop[std::size_t(k)]);  // the base moves both sides
  EXPECT_FALSE(LS::in_loop[std::size_t(BipedTree::idx_v[4])]);            // nor does the knee
  const auto model = makeBipedModel();
  const auto lm = makeBipedLoopModel(model);
  EXPECT_EQ(lm.rank_forward, 12);
  EXPECT_EQ(lm.rank_inverse, 12);
}

TEST(LoopConstraints, BipedClosedAtNeutral) {
  using namespace robots;
  const auto model = makeBipedModel();
  const auto lm = makeBipedLoopModel(model);
  Evaluator<BipedLoops> ev{model, lm, {}, {}};
  const Vec<BipedTree::NQ> q = bipedStandingConfiguration();
  EXPECT_LT(ev.phi(q).cwiseAbs().maxCoeff(), 1e-15);
  // J_la / J_lp are the actuated / passive columns of J_l.
  ev.J(q);
  for (int i = 0; i < BipedTree::NV_ACTUATED; ++i)
    EXPECT_EQ((ev.ld.Ja.col(i) - ev.ld.J.col(BipedTree::actuated_v[std::size_t(i)])).norm(), 0.0);
  for (int i = 0; i < BipedTree::NV_PASSIVE; ++i)
    EXPECT_EQ((ev.ld.Jp.col(i) - ev.ld.J.col(BipedTree::passive_v[std::size_t(i)])).norm(), 0.0);
  // Rod spin columns are zero (the redundancy the solvers resolve by minimum norm).
  for (int s = 0; s < 2; ++s)
    for (int rod : {BipedBodies::rod_a[s], BipedBodies::rod_b[s]})
      EXPECT_LT(ev.ld.J.col(BipedTree::idx_v[std::size_t(rod)] + 2).norm(), 1e-15);
}

TEST(LoopConstraints, BipedFiniteDifferencesRandomConfigurations) {
  using namespace robots;
  const auto model = makeBipedModel();
  const auto lm = makeBipedLoopModel(model);
  Evaluator<BipedLoops> ev{model, lm, {}, {}};
  std::mt19937 rng(test::kSeed);
  WorstError wPhi("biped: phi_dot = J_l v (FD, rel)"), wGamma("biped: d/dt(J_l v) = J_l a - gamma (FD, rel)");
  Vec<BipedTree::NQ> q;
  for (int n = 0; n < 300; ++n) {
    randomConfiguration(model, rng, q);  // loops not closed: spherical rows are exact everywhere
    checkAt(ev, q, rng, wPhi, wGamma, 0, BipedLoops::NC);
  }
  EXPECT_LT(wPhi.value(), 1e-7);
  EXPECT_LT(wGamma.value(), 1e-6);
}

template <ClosureKind K>
void branchPairTest(const char* name) {
  using BP = test::BranchPair<K>;
  using LS = typename BP::Loops;
  using Tree = typename BP::Tree;
  std::mt19937 rng(test::kSeed + 7);
  const std::string s(name);
  WorstError wPhiOn(s + ": phi_dot = J_l v, closed (FD, rel)");
  WorstError wLinOff(s + ": phi_dot = J_l v lin rows, open (FD, rel)");
  WorstError wGamma(s + ": d/dt(J_l v) = J_l a - gamma (FD, rel)");
  WorstError wClosed(s + ": |phi| at the closing configuration");
  WorstError wGammaOff(s + ": gamma, open configurations");
  for (int n = 0; n < 100; ++n) {
    const auto model = BP::makeModel(rng);
    Data<Tree> data;
    Vec<Tree::NQ> q;
    randomConfiguration(model, rng, q);
    const auto lm = BP::makeLoopsClosedAt(model, data, q, rng);
    Evaluator<LS> ev{model, lm, {}, {}};
    wClosed.add(ev.phi(q).cwiseAbs().maxCoeff());
    checkAt(ev, q, rng, wPhiOn, wGamma, 0, LS::NC);
    Vec<Tree::NQ> q2;
    randomConfiguration(model, rng, q2);
    checkAt(ev, q2, rng, wLinOff, wGammaOff, LS::NC - 3, LS::NC);
  }
  EXPECT_LT(wClosed.value(), 1e-12);
  EXPECT_LT(wPhiOn.value(), 1e-7);
  EXPECT_LT(wLinOff.value(), 1e-7);
  EXPECT_LT(wGamma.value(), 1e-6);
  EXPECT_LT(wGammaOff.value(), 1e-6);
}

TEST(LoopConstraints, WeldClosureFiniteDifferences) { branchPairTest<ClosureKind::Weld>("weld"); }
TEST(LoopConstraints, RevoluteClosureFiniteDifferences) { branchPairTest<ClosureKind::Revolute>("revolute"); }
TEST(LoopConstraints, SphericalClosureFiniteDifferences) { branchPairTest<ClosureKind::Spherical>("spherical"); }

TEST(LoopConstraints, RevoluteSwingResidualVanishesOnlyForRotationsAboutZ) {
  std::mt19937 rng(test::kSeed);
  std::uniform_real_distribution<Scalar> u(-3, 3);
  WorstError w("swing(Rz(t)) (should be 0)");
  for (int n = 0; n < 100; ++n) {
    w.add(detail::swingLog(exp3(Vector3(0, 0, u(rng)))).norm());
    const Vector3 tilt(u(rng) * 0.3, u(rng) * 0.3, 0);
    // A pure tilt is recovered exactly: swing(exp(tilt)) == tilt_xy.
    EXPECT_LT((detail::swingLog(exp3(tilt)) - tilt.head<2>()).norm(), 1e-12);
  }
  EXPECT_LT(w.value(), 1e-15);
}

TEST(LoopConstraints, FourBarClosedAtAssemblyAndPlanarRank) {
  using FB = test::FourBar;
  const auto model = FB::makeModel();
  auto lm = FB::makeLoops();
  Evaluator<FB::Loops> ev{model, lm, {}, {}};
  const Vec<3> q = Vec<3>::Zero();
  EXPECT_LT(ev.phi(q).cwiseAbs().maxCoeff(), 1e-15);
  initializeLoopModel(model, ev.data, lm, ev.ld, Vec<3>::Zero().eval());
  EXPECT_EQ(lm.rank_forward, 2);  // planar: 2 of the 5 revolute-closure rows are independent
  EXPECT_EQ(lm.rank_inverse, 2);
  std::mt19937 rng(test::kSeed);
  WorstError wPhi("four-bar: phi_dot = J_l v on the loop (FD)"), wGamma("four-bar: gamma (FD)");
  std::uniform_real_distribution<Scalar> u(-3, 3);
  for (int n = 0; n < 100; ++n) {
    Scalar cpl, rck;
    const Scalar th = u(rng);
    ASSERT_TRUE(FB::forward(th, cpl, rck));
    const Vec<3> qc(th, cpl, rck);
    EXPECT_LT(ev.phi(qc).cwiseAbs().maxCoeff(), 1e-12);
    checkAt(ev, qc, rng, wPhi, wGamma, 0, 5);
  }
  EXPECT_LT(wPhi.value(), 1e-7);
  EXPECT_LT(wGamma.value(), 1e-6);
}

}  // namespace
}  // namespace spwbc
