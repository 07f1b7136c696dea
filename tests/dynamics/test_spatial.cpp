// Spatial algebra against independent definitions: Rodrigues vs Eigen's AngleAxis, the 6×6
// Plücker matrices of Featherstone (eqs. 2.24-2.27), crf = -crmᵀ, I_B = X*ᵀ I_A X (eq. 2.66).
#include <gtest/gtest.h>

#include <numbers>

#include "random_state.hpp"
#include "spwbc/spatial.hpp"

using namespace spwbc;
using namespace spwbc::test;

namespace {
SE3 randomSE3(std::mt19937& rng) {
  const Vector3 w = randomVector<3>(rng, 3.0);
  return SE3(Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix(), randomVector<3>(rng, 2.0));
}
Matrix6 crm(const Motion& m) {  // Featherstone eq. 2.31
  Matrix6 X = Matrix6::Zero();
  X.topLeftCorner<3, 3>() = skew(m.head<3>());
  X.bottomLeftCorner<3, 3>() = skew(m.tail<3>());
  X.bottomRightCorner<3, 3>() = skew(m.head<3>());
  return X;
}
}  // namespace

TEST(Spatial, ExpMatchesAngleAxisAndLogInverts) {
  std::mt19937 rng(kSeed);
  WorstError e_exp("exp3 vs AngleAxis"), e_log("log3(exp3(w)) - w");
  for (int k = 0; k < 2000; ++k) {
    Vector3 w = randomVector<3>(rng, 1.0);
    const Scalar t = (k % 4 == 0) ? 1e-9 * (k % 7) : (k % 4 == 1 ? std::numbers::pi - 1e-7 * (k % 5) : 3.0 * (k % 13) / 13.0);
    if (w.norm() > 0) w = w.normalized() * t;
    const Matrix3 R = exp3(w);
    const Matrix3 Rref = w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() : Matrix3::Identity();
    e_exp.add((R - Rref).norm());
    // at exactly pi, +w and -w are both valid logarithms: compare through exp there
    e_log.add(t < std::numbers::pi - 1e-12 ? (log3(R) - w).norm() : (exp3(log3(R)) - R).norm());
    EXPECT_LT((R.transpose() * R - Matrix3::Identity()).norm(), 1e-14);
  }
  EXPECT_LT(e_exp.value(), 1e-14);
  EXPECT_LT(e_log.value(), 1e-6);  // near pi the log is ill-conditioned (O(sqrt eps))
}

TEST(Spatial, QuaternionExpLog) {
  std::mt19937 rng(kSeed);
  WorstError e("quatExp vs exp3, quatLog inverse");
  for (int k = 0; k < 1000; ++k) {
    const Vector3 w = randomVector<3>(rng, 1.5);
    e.add((quatExp(w).toRotationMatrix() - exp3(w)).norm());
    e.add((quatLog(quatExp(w)) - w).norm());
  }
  EXPECT_LT(e.value(), 1e-13);
}

TEST(Spatial, TransformsMatchPluckerMatrices) {
  std::mt19937 rng(kSeed);
  WorstError e("SE3 actions vs 6x6 Plücker matrices");
  for (int k = 0; k < 500; ++k) {
    const SE3 M = randomSE3(rng), N = randomSE3(rng);
    const Motion m = randomVector<6>(rng);
    const Force f = randomVector<6>(rng);
    // Featherstone: aXb = [E 0; -E rx E] with E = Rᵀ... here written directly from aMb = (R, p).
    Matrix6 X = Matrix6::Zero();
    X.topLeftCorner<3, 3>() = M.R;
    X.bottomRightCorner<3, 3>() = M.R;
    X.bottomLeftCorner<3, 3>() = skew(M.p) * M.R;
    const Matrix6 Xf = X.inverse().transpose();  // force transform aX*b = aXb^-T
    e.add((M.actMotion(m) - X * m).norm());
    e.add((M.actInvMotion(m) - X.inverse() * m).norm());
    e.add((M.actForce(f) - Xf * f).norm());
    e.add((M.actInvForce(f) - Xf.inverse() * f).norm());
    e.add(((M * N).toActionMatrix() - M.toActionMatrix() * N.toActionMatrix()).norm());
    e.add((M.inverse().toActionMatrix() - X.inverse()).norm());
    // power is invariant: (X m)·(X* f) = m·f
    e.add(std::abs(M.actMotion(m).dot(M.actForce(f)) - m.dot(f)));
  }
  EXPECT_LT(e.value(), 1e-12);
}

TEST(Spatial, CrossProductsMatchCrmCrf) {
  std::mt19937 rng(kSeed);
  WorstError e("crossMotion/crossForce vs crm, -crmᵀ");
  for (int k = 0; k < 500; ++k) {
    const Motion a = randomVector<6>(rng), b = randomVector<6>(rng);
    const Force f = randomVector<6>(rng);
    e.add((crossMotion(a, b) - crm(a) * b).norm());
    e.add((crossForce(a, f) + crm(a).transpose() * f).norm());
  }
  EXPECT_LT(e.value(), 1e-13);
}

TEST(Spatial, InertiaMatrixTransformAndKineticEnergy) {
  std::mt19937 rng(kSeed);
  WorstError e("Inertia: X*ᵀ I X, energy, com");
  for (int k = 0; k < 500; ++k) {
    const Scalar m = 0.1 + std::abs(randomVector<1>(rng)[0]) * 5;
    const Vector3 c = randomVector<3>(rng, 0.5);
    Matrix3 A = Mat<3, 3>::Zero();
    for (int r = 0; r < 3; ++r) A.col(r) = randomVector<3>(rng);
    const Matrix3 Ic = A * A.transpose() + 0.01 * Matrix3::Identity();
    const Inertia Y = Inertia::FromMassComInertia(m, c, Ic);
    const Motion v = randomVector<6>(rng);
    // 6×6 form of Featherstone eq. 2.63 written independently
    Matrix6 Iref;
    Iref << Ic - m * skew(c) * skew(c), m * skew(c), -m * skew(c), m * Matrix3::Identity();
    e.add((Y.matrix() - Iref).norm());
    e.add((Y * v - Iref * v).norm());
    // kinetic energy of the body from the velocity of its CoM: ½ m |v_c|² + ½ ωᵀ Ic ω
    const Vector3 vc = v.tail<3>() + v.head<3>().cross(c);
    e.add(std::abs(0.5 * v.dot(Y * v) - (0.5 * m * vc.squaredNorm() + 0.5 * v.head<3>().dot(Ic * v.head<3>()))));
    // change of frame: I_a = aX*b I_b bXa = X^-T I X^-1
    const SE3 M = randomSE3(rng);
    const Matrix6 Xinv = M.inverse().toActionMatrix();
    e.add((Y.transformed(M).matrix() - Xinv.transpose() * Y.matrix() * Xinv).norm());
    e.add((Y.com() - c).norm() + (Y.inertiaAboutCom() - Ic).norm());
  }
  EXPECT_LT(e.value(), 1e-11);
}
