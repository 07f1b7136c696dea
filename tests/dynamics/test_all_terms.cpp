// computeAllTerms against the single algorithms it replaces in a tick (crba, computeJointJacobians,
// nonLinearEffects, computeBiasAccelerations, forwardKinematics), field by field, on random states
// of the reference biped. (Its independent check is tests/mujoco: AllTermsMatchAtRandomStates.)
#include <gtest/gtest.h>

#include "random_state.hpp"
#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped.hpp"

using namespace spwbc;
using namespace spwbc::test;

TEST(AllTerms, EqualsTheSingleAlgorithms) {
  const auto model = robots::makeBipedModel();
  static robots::BipedData all, one;
  std::mt19937 rng(kSeed + 11);
  WorstError e_M("computeAllTerms M vs crba"), e_nle("computeAllTerms nle vs nonLinearEffects"),
      e_J("computeAllTerms J vs computeJointJacobians"), e_oMi("computeAllTerms oMi, liMi vs forwardKinematics"),
      e_v("computeAllTerms v, a vs computeBiasAccelerations"), e_f("computeAllTerms f, a_gf vs nonLinearEffects"),
      e_dJv("computeAllTerms frameBiasAcceleration (3 frames)");
  for (int s = 0; s < 100; ++s) {
    Vec<39> q;
    randomConfiguration(model, rng, q);
    const Vec<34> v = randomVector<34>(rng, 3.0);
    computeAllTerms(model, all, q, v);
    crba(model, one, q);
    e_M.add(relError(all.M, one.M));
    EXPECT_EQ((all.M - all.M.transpose()).norm(), 0.0);
    computeJointJacobians(model, one, q);
    e_J.add(relError(all.J, one.J));
    nonLinearEffects(model, one, q, v);
    e_nle.add(relError(all.nle, one.nle));
    for (std::size_t b = 0; b < 21; ++b) {
      e_f.add(relError(all.f[b], one.f[b]));
      e_f.add(relError(all.a_gf[b], one.a_gf[b]));
    }
    computeBiasAccelerations(model, one, q, v);
    for (std::size_t b = 0; b < 21; ++b) {
      e_oMi.add(relError(all.oMi[b].R, one.oMi[b].R) + relError(all.oMi[b].p, one.oMi[b].p));
      e_oMi.add(relError(all.liMi[b].R, one.liMi[b].R) + relError(all.liMi[b].p, one.liMi[b].p));
      e_v.add(relError(all.v[b], one.v[b]));
      e_v.add(relError(all.a[b], one.a[b]));
    }
    const SE3 off(exp3(Vector3(0.1, -0.2, 0.3)), Vector3(0.05, 0.0, -0.04));
    for (int body : {0, 6, 16})
      for (ReferenceFrame f : {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned})
        e_dJv.add(relError(frameBiasAcceleration(model, all, body, off, f), frameBiasAcceleration(model, one, body, off, f)));
  }
  // Measured: M, J, placements, v, a, dJv identical (0: same operations in the same order); nle,
  // f and a_gf differ by rounding only (worst 1.2e-15: the gravity offset is added as [0; oRᵀ(-g)]
  // instead of being propagated body to body). 1e-14 is ~10x the rounding level.
  EXPECT_LE(e_M.value(), 1e-14);
  EXPECT_LE(e_J.value(), 1e-14);
  EXPECT_LE(e_oMi.value(), 1e-14);
  EXPECT_LE(e_v.value(), 1e-14);
  EXPECT_LE(e_dJv.value(), 1e-14);
  EXPECT_LE(e_nle.value(), 1e-14);
  EXPECT_LE(e_f.value(), 1e-14);
}
