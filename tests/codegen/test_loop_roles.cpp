// Per-solve roles of the loop solvers (loops/solvers.hpp) on generated models:
//   - a sensed passive joint (an encoder on the parallelogram knee's shank joint) is known to the
//     forward solver: held at its value, and a reading inconsistent with the motor is reported
//     (KnownJointMoved), where the plain forward solve "succeeds" by inventing a knee angle;
//   - the inverse solver reports a serial target it cannot meet (TargetNotMet), both when the
//     motors' bounds forbid it and when two serial targets of a 1-DoF loop disagree.
// References: the parallelogram's unit transmission (knee = motor, coupler = -motor, analytic) and
// MuJoCo-independent closure residuals; the statuses are the claims.
#include <cmath>

#include "ankle.hpp"
#include "ball_weld.hpp"
#include "alloc_counter.hpp"
#include "knee_leg.hpp"
#include "test_utils.hpp"

namespace {

using namespace spwbc;

struct KneeLeg {
  using B = knee_leg::Bodies;
  knee_leg::Model model = knee_leg::makeModel();
  knee_leg::LoopModel lm = knee_leg::makeLoopModel(model);
  knee_leg::LoopData ld;
  static constexpr int q_knee = knee_leg::Tree::idx_q[B::shank], q_motor = knee_leg::Tree::idx_q[B::knee_motor];
  static constexpr int q_coupler = knee_leg::Tree::idx_q[B::knee_coupler];
  static constexpr int v_knee = knee_leg::Tree::idx_v[B::shank], v_motor = knee_leg::Tree::idx_v[B::knee_motor];
  static constexpr int v_coupler = knee_leg::Tree::idx_v[B::knee_coupler];
  LoopKnowns<knee_leg::Loops> encoder = LoopKnowns<knee_leg::Loops>().body(B::shank);
  Vec<knee_leg::Tree::NQ> at(Scalar motor, Scalar knee, Scalar coupler) const {
    Vec<knee_leg::Tree::NQ> q = knee_leg::referenceConfiguration();
    q[q_motor] = motor;
    q[q_knee] = knee;
    q[q_coupler] = coupler;
    return q;
  }
};
knee_leg::Data kneeData;

TEST(SensedPassiveJoint, ConsistentEncoderIsHeldAndTheRestSolved) {
  KneeLeg k;
  static_assert(knee_leg::Loops::NV_FORWARD == 2, "knee and coupler are the forward unknowns");
  Vec<knee_leg::Tree::NQ> q = k.at(1.1, 1.1, -0.9);  // encoder reads the true knee angle 1.1
  const LoopSolverResult r = solveForwardPosition(k.model, kneeData, k.lm, k.ld, q, k.encoder);
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  EXPECT_EQ(q[KneeLeg::q_knee], 1.1);                  // held exactly
  EXPECT_NEAR(q[KneeLeg::q_coupler], -1.1, 1e-11);     // parallelogram: coupler = -motor (analytic)
  // Velocity level: encoder rate consistent (= motor rate) → coupler rate -motor rate.
  Vec<knee_leg::Tree::NV> v = Vec<knee_leg::Tree::NV>::Zero();
  v[KneeLeg::v_motor] = 0.7;
  v[KneeLeg::v_knee] = 0.7;
  const LoopSolverResult rv = solveForwardVelocity(k.model, kneeData, k.lm, k.ld, q, v, k.encoder);
  ASSERT_TRUE(rv.ok()) << to_string(rv.status);
  EXPECT_EQ(v[KneeLeg::v_knee], 0.7);
  EXPECT_NEAR(v[KneeLeg::v_coupler], -0.7, 1e-11);
}

TEST(SensedPassiveJoint, InconsistentEncoderReportsKnownJointMoved) {
  KneeLeg k;
  // The encoder says 1.0 while the motor at 1.1 forces the knee to 1.1 (unit transmission).
  const Vec<knee_leg::Tree::NQ> q0 = k.at(1.1, 1.0, -1.0);
  // Without the role the solver "succeeds" by moving the sensed joint: the defect being fixed.
  Vec<knee_leg::Tree::NQ> plain = q0;
  ASSERT_TRUE(solveForwardPosition(k.model, kneeData, k.lm, k.ld, plain).ok());
  EXPECT_NEAR(plain[KneeLeg::q_knee], 1.1, 1e-11);
  // With it: failure, the sensed joint named, by how much it would have had to move, q untouched.
  Vec<knee_leg::Tree::NQ> q = q0;
  const LoopSolverResult r = solveForwardPosition(k.model, kneeData, k.lm, k.ld, q, k.encoder);
  EXPECT_EQ(r.status, LoopSolverStatus::KnownJointMoved) << to_string(r.status);
  EXPECT_EQ(r.moved_v, KneeLeg::v_knee);
  EXPECT_NEAR(r.moved, 0.1, 1e-9);  // |1.1 - 1.0|, analytic
  EXPECT_EQ(q, q0);
  EXPECT_STREQ(to_string(r.status), "known-joint-moved");
  // Velocity level: encoder rate 0.5 against a motor rate 0.7.
  Vec<knee_leg::Tree::NQ> qc = k.at(1.1, 1.1, -1.1);
  ASSERT_TRUE(solveForwardPosition(k.model, kneeData, k.lm, k.ld, qc).ok());
  Vec<knee_leg::Tree::NV> v = Vec<knee_leg::Tree::NV>::Zero();
  v[KneeLeg::v_motor] = 0.7;
  v[KneeLeg::v_knee] = 0.5;
  const Vec<knee_leg::Tree::NV> v0 = v;
  const LoopSolverResult rv = solveForwardVelocity(k.model, kneeData, k.lm, k.ld, qc, v, k.encoder);
  EXPECT_EQ(rv.status, LoopSolverStatus::KnownJointMoved) << to_string(rv.status);
  EXPECT_EQ(rv.moved_v, KneeLeg::v_knee);
  EXPECT_NEAR(rv.moved, 0.2, 1e-9);
  EXPECT_EQ(v, v0);
}

TEST(InverseSolver, SerialTargetBeyondTheMotorBoundsIsReported) {
  using T = ankle::Tree;
  auto model = ankle::makeModel();
  const auto lm = ankle::makeLoopModel(model);
  static ankle::Data data;
  ankle::LoopData ld;
  const int q_pitch = T::idx_q[ankle::Bodies::ankle_pitch];
  // Reachable within the motor limits: Success, the targets untouched.
  Vec<T::NQ> q = ankle::referenceConfiguration();
  q[q_pitch] = -0.3;
  LoopSolverResult r = solveInversePosition(model, data, lm, ld, q);
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  EXPECT_EQ(q[q_pitch], -0.3);
  // Motors limited to ±0.1 rad: the same target needs more.
  for (int b : {ankle::Bodies::motor_a, ankle::Bodies::motor_b}) {
    model.lowerPositionLimit[T::idx_q[std::size_t(b)]] = -0.1;
    model.upperPositionLimit[T::idx_q[std::size_t(b)]] = 0.1;
  }
  q = ankle::referenceConfiguration();
  q[q_pitch] = -0.3;
  const Vec<T::NQ> q0 = q;
  r = solveInversePosition(model, data, lm, ld, q);
  EXPECT_EQ(r.status, LoopSolverStatus::TargetNotMet) << to_string(r.status);
  EXPECT_TRUE(r.moved_v == T::idx_v[ankle::Bodies::ankle_pitch] || r.moved_v == T::idx_v[ankle::Bodies::ankle_roll]);
  EXPECT_GT(r.moved, 0.01);
  EXPECT_EQ(q, q0);
}

TEST(InverseSolver, InconsistentSerialTargetsOfAOneDofLoopAreReported) {
  using T = ball_weld::Tree;
  using B = ball_weld::Bodies;
  const auto model = ball_weld::makeModel();
  const auto lm = ball_weld::makeLoopModel(model);
  static ball_weld::Data data;
  ball_weld::LoopData ld;
  // The weld leaves one DoF: d (actuated, serial) determines e (passive, serial).
  static_assert(T::mechanisms[B::d] == Mechanism::Serial && T::mechanisms[B::e] == Mechanism::Serial);
  Vec<T::NQ> qc = ball_weld::referenceConfiguration();
  qc[T::idx_q[B::d]] = 0.2;
  ASSERT_TRUE(solveForwardPosition(model, data, lm, ld, qc).ok());
  // Consistent targets (d, e) from the closed configuration: Success.
  Vec<T::NQ> q = ball_weld::referenceConfiguration();
  q[T::idx_q[B::d]] = qc[T::idx_q[B::d]];
  q[T::idx_q[B::e]] = qc[T::idx_q[B::e]];
  LoopSolverResult r = solveInversePosition(model, data, lm, ld, q);
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  // e off by 0.05 rad: no parallel motion closes the weld.
  q = ball_weld::referenceConfiguration();
  q[T::idx_q[B::d]] = qc[T::idx_q[B::d]];
  q[T::idx_q[B::e]] = qc[T::idx_q[B::e]] + 0.05;
  const Vec<T::NQ> q0 = q;
  r = solveInversePosition(model, data, lm, ld, q);
  EXPECT_EQ(r.status, LoopSolverStatus::TargetNotMet) << to_string(r.status);
  EXPECT_TRUE(r.moved_v == T::idx_v[B::d] || r.moved_v == T::idx_v[B::e]) << r.moved_v;
  EXPECT_EQ(q, q0);
}

TEST(LoopRoles, HeldAndDiagnosticSolvesDoNotAllocate) {
  KneeLeg k;
  Vec<knee_leg::Tree::NQ> good = k.at(1.1, 1.1, -0.9), bad = k.at(1.1, 1.0, -1.0);
  Vec<knee_leg::Tree::NV> v = Vec<knee_leg::Tree::NV>::Zero();
  v[KneeLeg::v_motor] = 0.7;
  LoopSolverResult r1, r2, r3, r4;
  long allocations = 0;
  {
    spwbc::test::NoMallocScope scope;
    r1 = solveForwardPosition(k.model, kneeData, k.lm, k.ld, good, k.encoder);
    r2 = solveForwardPosition(k.model, kneeData, k.lm, k.ld, bad, k.encoder);  // + the diagnostic solve
    r3 = solveForwardVelocity(k.model, kneeData, k.lm, k.ld, good, v, k.encoder);
    r4 = solveInverseVelocity(k.model, kneeData, k.lm, k.ld, good, v);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(r1.ok());
  EXPECT_EQ(r2.status, LoopSolverStatus::KnownJointMoved);
  EXPECT_EQ(r3.status, LoopSolverStatus::KnownJointMoved);  // knee rate 0 held against motor rate 0.7
  EXPECT_TRUE(r4.ok());
}

}  // namespace
