// Jacobians, J̇v and the CoM Jacobian against central finite differences along the exact flow
// q(t) of q̇ = v (so that v̇ = 0 along it).
#include <gtest/gtest.h>

#include "random_state.hpp"
#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped.hpp"

using namespace spwbc;
using namespace spwbc::test;
using robots::BipedTree;
using Q = Vec<BipedTree::NQ>;
using V = Vec<BipedTree::NV>;

namespace {
struct Fixture {
  robots::BipedModel model = robots::makeBipedModel();
  robots::BipedData data;
  std::mt19937 rng{kSeed};
  SE3 randomPlacement() {
    const Vector3 w = randomVector<3>(rng, 1.0);
    return SE3(exp3(w), randomVector<3>(rng, 0.2));
  }
};

/// Velocity of frame oMf(t) from poses at ±h, in the convention of `frame`.
Motion fdVelocity(const SE3& Tm, const SE3& Tp, const SE3& T0, Scalar h, ReferenceFrame frame) {
  const Vector3 pdot = (Tp.p - Tm.p) / (2 * h);
  const Vector3 w_world = log3(Tp.R * Tm.R.transpose()) / (2 * h);
  Motion out;
  switch (frame) {
    case ReferenceFrame::LocalWorldAligned: out << w_world, pdot; break;
    case ReferenceFrame::World: out << w_world, pdot - w_world.cross(T0.p); break;
    case ReferenceFrame::Local: out << T0.R.transpose() * w_world, T0.R.transpose() * pdot; break;
  }
  return out;
}
constexpr ReferenceFrame kFrames[] = {ReferenceFrame::Local, ReferenceFrame::World, ReferenceFrame::LocalWorldAligned};
}  // namespace

TEST(Kinematics, FrameJacobiansMatchFiniteDifferences) {
  Fixture f;
  WorstError e("frame Jacobian vs FD (all bodies, 3 frames)");
  const Scalar h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    Q q;
    randomConfiguration(f.model, f.rng, q);
    const V v = randomVector<34>(f.rng);
    const SE3 pl = f.randomPlacement();
    const Q qp = flow(f.model, q, v, h), qm = flow(f.model, q, v, -h);
    for (int b = 0; b < 21; ++b) {
      forwardKinematics(f.model, f.data, qp);
      const SE3 Tp = f.data.oMi[std::size_t(b)] * pl;
      forwardKinematics(f.model, f.data, qm);
      const SE3 Tm = f.data.oMi[std::size_t(b)] * pl;
      computeJointJacobians(f.model, f.data, q);
      const SE3 T0 = f.data.oMi[std::size_t(b)] * pl;
      for (ReferenceFrame fr : kFrames) {
        Mat<6, 34> J;
        getFrameJacobian(f.model, f.data, b, pl, fr, J);
        e.add((J * v - fdVelocity(Tm, Tp, T0, h, fr)).norm());
        // columns of DoFs that do not move the body are exactly zero
        for (int c = 0; c < 34; ++c) {
          if (!BipedTree::support[std::size_t(b)][std::size_t(c)]) {
            EXPECT_EQ(J.col(c).norm(), 0.0);
          }
        }
      }
      Mat<3, 34> Jp;
      getPointJacobian(f.model, f.data, b, pl.p, Jp);
      e.add((Jp * v - (Tp.p - Tm.p) / (2 * h)).norm());
    }
  }
  EXPECT_LT(e.value(), 1e-7);
}

TEST(Kinematics, BiasAccelerationMatchesFiniteDifferenceOfJv) {
  // J̇v = d/dt (J(q(t)) v) along q̇ = v, v constant.
  Fixture f;
  WorstError e("frameBiasAcceleration vs FD of J v (3 frames)");
  const Scalar h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    Q q;
    randomConfiguration(f.model, f.rng, q);
    const V v = randomVector<34>(f.rng);
    const SE3 pl = f.randomPlacement();
    const Q qp = flow(f.model, q, v, h), qm = flow(f.model, q, v, -h);
    for (int b = 0; b < 21; ++b) {
      for (ReferenceFrame fr : kFrames) {
        Mat<6, 34> Jp, Jm;
        computeJointJacobians(f.model, f.data, qp);
        getFrameJacobian(f.model, f.data, b, pl, fr, Jp);
        computeJointJacobians(f.model, f.data, qm);
        getFrameJacobian(f.model, f.data, b, pl, fr, Jm);
        const Motion fd = (Jp * v - Jm * v) / (2 * h);
        computeBiasAccelerations(f.model, f.data, q, v);
        const Motion a = frameBiasAcceleration(f.model, f.data, b, pl, fr);
        e.add((a - fd).norm() / std::max(1.0, fd.norm()));
        if (fr == ReferenceFrame::LocalWorldAligned)
          e.add((pointBiasAcceleration(f.model, f.data, b, pl.p) - fd.tail<3>()).norm() / std::max(1.0, fd.norm()));
      }
    }
  }
  EXPECT_LT(e.value(), 1e-6);
}

TEST(Kinematics, AccelerationsAreJacobianTimesVdotPlusBias) {
  Fixture f;
  WorstError e("FK acceleration vs J v̇ + J̇v (Local)");
  for (int k = 0; k < 50; ++k) {
    Q q;
    randomConfiguration(f.model, f.rng, q);
    const V v = randomVector<34>(f.rng), a = randomVector<34>(f.rng);
    computeBiasAccelerations(f.model, f.data, q, v);
    std::array<Motion, 21> bias;
    for (int b = 0; b < 21; ++b) bias[std::size_t(b)] = frameBiasAcceleration(f.model, f.data, b, SE3(), ReferenceFrame::Local);
    computeJointJacobians(f.model, f.data, q);
    std::array<Mat<6, 34>, 21> J;
    for (int b = 0; b < 21; ++b) getBodyJacobian(f.model, f.data, b, ReferenceFrame::Local, J[std::size_t(b)]);
    forwardKinematics(f.model, f.data, q, v, a);
    for (int b = 0; b < 21; ++b)
      e.add((f.data.a[std::size_t(b)] - (J[std::size_t(b)] * a + bias[std::size_t(b)])).norm());
  }
  EXPECT_LT(e.value(), 1e-12);
}

TEST(Kinematics, CenterOfMassAndItsJacobian) {
  Fixture f;
  WorstError e_com("CoM vs mass-weighted body CoMs"), e_j("CoM Jacobian vs FD");
  const Scalar h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    Q q;
    randomConfiguration(f.model, f.rng, q);
    const V v = randomVector<34>(f.rng);
    const Vector3 c = centerOfMass(f.model, f.data, q);
    Vector3 ref = Vector3::Zero();
    for (int b = 0; b < 21; ++b)
      ref += f.model.inertia[std::size_t(b)].m * f.data.oMi[std::size_t(b)].actPoint(f.model.inertia[std::size_t(b)].com());
    ref /= 60.0;
    e_com.add((c - ref).norm());
    const Vector3 cp = centerOfMass(f.model, f.data, flow(f.model, q, v, h));
    const Vector3 cm = centerOfMass(f.model, f.data, flow(f.model, q, v, -h));
    jacobianCenterOfMass(f.model, f.data, q);
    e_j.add((f.data.Jcom * v - (cp - cm) / (2 * h)).norm());
  }
  EXPECT_LT(e_com.value(), 1e-14);
  EXPECT_LT(e_j.value(), 1e-8);
}
