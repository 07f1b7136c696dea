// Axis-typed revolute joints (JointRevoluteX/Y/Z) and the joint-specialised kernels: the joint
// functions against Rodrigues' formula (exp3) and the run-time-axis JointRevolute, the kernels
// against the general SE3 actions, and every algorithm on robots::BipedTree (axis-typed; tests/mujoco
// checks it against MuJoCo) against the same algorithm on the biped with run-time-axis joints
// (the general kernels), with the placements as built (no rotation: the structured path) and with
// rotated placements (the general path).
#include <gtest/gtest.h>

#include "biped_runtime_axis_tree.hpp"
#include "random_state.hpp"
#include "spwbc/algorithms.hpp"

using namespace spwbc;
using namespace spwbc::test;

namespace {
template <int K>
void checkAxisJoint(std::mt19937& rng, WorstError& e) {
  using JA = JointRevoluteAxis<K>;
  const Vector3 axis = Vector3::Unit(K);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int s = 0; s < 50; ++s) {
    const Vec<1> q(u(rng)), qd(u(rng));
    Matrix3 R, Rg;
    JA::rotation(axis, q, R);
    JointRevolute::rotation(axis, q, Rg);
    e.add((R - exp3(q[0] * axis)).norm());
    e.add((R - Rg).norm());
    e.add((JA::motion(axis, qd) - JointRevolute::motion(axis, qd)).norm());
    e.add((JA::subspace(axis) - JointRevolute::subspace(axis)).norm());
    const Mat<6, 2> F = Mat<6, 2>::Random();
    e.add((JA::projectForce(axis, F) - JointRevolute::projectForce(axis, F)).norm());
    // Kernels on a placement (R_K(q), p): structured (plain) path vs the general SE3 actions.
    const SE3 M(R, Vector3(u(rng), u(rng), u(rng)));
    const Motion m = randomVector<6>(rng, 3.0);
    e.add((detail::childActInvMotion<JA>(M, true, m) - M.actInvMotion(m)).norm());
    e.add((detail::childActForce<JA>(M, true, m) - M.actForce(m)).norm());
    Motion v = randomVector<6>(rng), a = randomVector<6>(rng);
    Motion vg = v, ag = a;
    detail::addJointMotion<JA>(axis, qd, v, a);
    detail::addJointMotion<JointRevolute>(axis, qd, vg, ag);
    e.add((v - vg).norm() + (a - ag).norm());
    Mat<6, 1> c, cg;
    detail::worldMotionSubspace<JA>(M, axis, c);
    detail::worldMotionSubspace<JointRevolute>(M, axis, cg);
    e.add((c - cg).norm());
  }
}
}  // namespace

// The ball joint's and the free flyer's World-frame subspace columns (formed directly) against the
// action of oX_i on S.
TEST(JointAxis, BallAndFreeFlyerWorldSubspacesAreTheActionOnS) {
  std::mt19937 rng(kSeed + 22);
  WorstError e("worldMotionSubspace vs actMotionBlock(oMi, S)");
  for (int k = 0; k < 200; ++k) {
    const SE3 M(exp3(randomVector<3>(rng, 3.0)), randomVector<3>(rng, 2.0));
    Mat<6, 3> cb, cb_ref;
    detail::worldMotionSubspace<JointSpherical>(M, Vector3::UnitZ(), cb);
    actMotionBlock(M, JointSpherical::subspace(Vector3::UnitZ()), cb_ref);
    Mat<6, 6> cf, cf_ref;
    detail::worldMotionSubspace<JointFreeFlyer>(M, Vector3::UnitZ(), cf);
    actMotionBlock(M, JointFreeFlyer::subspace(Vector3::UnitZ()), cf_ref);
    e.add((cb - cb_ref).cwiseAbs().maxCoeff());
    e.add((cf - cf_ref).cwiseAbs().maxCoeff());
  }
  // Measured 2026-12-22: 0 (the same products; the action multiplies by S's ones and zeros).
  EXPECT_LE(e.value(), 1e-15);
}

TEST(JointAxis, MatchesRodriguesAndTheRunTimeAxisJoint) {
  std::mt19937 rng(kSeed + 21);
  WorstError e("JointRevoluteX/Y/Z and kernels vs exp3 / JointRevolute / SE3");
  checkAxisJoint<0>(rng, e);
  checkAxisJoint<1>(rng, e);
  checkAxisJoint<2>(rng, e);
  // Measured 4.4e-16 (rounding of the 3-term sums); 1e-14 leaves ~20x.
  EXPECT_LE(e.value(), 1e-14);
}

TEST(JointAxis, ModelAxesFollowTheJointTypes) {
  robots::BipedModel m;  // the constructor sets the typed joints' axes
  EXPECT_TRUE(m.axesMatchJointTypes());
  EXPECT_EQ(m.axis[1], Vector3::UnitZ());
  EXPECT_EQ(m.axis[2], Vector3::UnitX());
  EXPECT_EQ(m.axis[3], Vector3::UnitY());
  EXPECT_TRUE(robots::makeBipedModel().axesMatchJointTypes());  // the biped's axes fit the types
  m.axis[2] = Vector3::UnitY();
  EXPECT_FALSE(m.axesMatchJointTypes());
}

TEST(JointAxis, AxisTypedBipedEqualsTheRunTimeAxisBiped) {
  for (const bool rotated : {false, true}) {
    auto gm = makeBipedRuntimeAxisModel();
    auto am = robots::makeBipedModel();
    if (rotated)  // rotate some joint placements (and the parent-side frames with them): general path
      for (int b : {2, 5, 9, 13, 16}) {
        const Matrix3 R = exp3(Vector3(0.3, -0.2, 0.1 * b));
        gm.jointPlacement[std::size_t(b)].R = R;
        am.jointPlacement[std::size_t(b)].R = R;
      }
    static Data<BipedRuntimeAxisTree> gd;
    static robots::BipedData ad;
    std::mt19937 rng(kSeed + 22);
    const std::string tag = rotated ? " (rotated placements)" : " (placements as built)";
    WorstError e_dyn("axis-typed vs run-time axis: rnea, nle, g, H" + tag),
        e_kin("axis-typed vs run-time axis: oMi, J, v, a, Jcom" + tag),
        e_all("axis-typed vs run-time axis: computeAllTerms" + tag);
    for (int s = 0; s < 100; ++s) {
      Vec<39> q;
      randomConfiguration(gm, rng, q);
      const Vec<34> v = randomVector<34>(rng, 3.0), a = randomVector<34>(rng, 5.0);
      e_dyn.add(relError(rnea(am, ad, q, v, a), rnea(gm, gd, q, v, a)));
      e_dyn.add(relError(nonLinearEffects(am, ad, q, v), nonLinearEffects(gm, gd, q, v)));
      e_dyn.add(relError(computeGeneralizedGravity(am, ad, q), computeGeneralizedGravity(gm, gd, q)));
      e_dyn.add(relError(crba(am, ad, q), crba(gm, gd, q)));
      forwardKinematics(am, ad, q, v, a);
      forwardKinematics(gm, gd, q, v, a);
      for (std::size_t b = 0; b < 21; ++b) {
        e_kin.add(relError(ad.oMi[b].R, gd.oMi[b].R) + relError(ad.oMi[b].p, gd.oMi[b].p));
        e_kin.add(relError(ad.v[b], gd.v[b]) + relError(ad.a[b], gd.a[b]));
      }
      forwardKinematics(am, ad, q, v);
      forwardKinematics(gm, gd, q, v);
      for (std::size_t b = 0; b < 21; ++b) e_kin.add(relError(ad.v[b], gd.v[b]));
      e_kin.add(relError(jacobianCenterOfMass(am, ad, q), jacobianCenterOfMass(gm, gd, q)));
      e_kin.add(relError(ad.J, gd.J) + relError(ad.Jcom, gd.Jcom));
      computeAllTerms(am, ad, q, v);
      computeAllTerms(gm, gd, q, v);
      e_all.add(relError(ad.M, gd.M) + relError(ad.nle, gd.nle) + relError(ad.J, gd.J));
      for (std::size_t b = 0; b < 21; ++b) e_all.add(relError(ad.a[b], gd.a[b]) + relError(ad.v[b], gd.v[b]));
    }
    // Measured 0 (bitwise equal: the structured products only skip exact zeros and ones, and a
    // rotated placement takes the general path). 2e-14 allows for a compiler contracting the two
    // paths differently (FMA) without hiding a wrong kernel, whose error would be O(1).
    EXPECT_LE(e_dyn.value(), 2e-14);
    EXPECT_LE(e_kin.value(), 2e-14);
    EXPECT_LE(e_all.value(), 2e-14);
  }
}
