// No heap in any loop function or solver: Eigen's runtime malloc check plus a counting operator new
// (tests/common/alloc_counter.hpp), around every call of the loops layer.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "loop_test_models.hpp"
#include "spwbc/robots/biped_loops.hpp"
#include "test_utils.hpp"

namespace spwbc {
namespace {

template <class LS>
void exerciseAll(const Model<typename LS::Tree>& model, Data<typename LS::Tree>& data, LoopModel<LS>& lm,
                 LoopData<LS>& ld, const Vec<LS::NQ>& q0, Vec<LS::NQ>& q, Vec<LS::NV>& v, Vec<LS::NV>& a,
                 int& successes) {
  forwardKinematics(model, data, q0);
  computeLoopResidual(model, data, lm, ld);
  computeJointJacobians(model, data, q0);
  computeLoopJacobian(model, data, lm, ld);
  computeBiasAccelerations(model, data, q0, v);
  computeLoopBias(model, data, lm, ld);
  initializeLoopModel(model, data, lm, ld, q0);
  q = q0;
  successes += solveForwardPosition(model, data, lm, ld, q).ok();
  successes += solveForwardVelocity(model, data, lm, ld, q, v).ok();
  successes += solveForwardAcceleration(model, data, lm, ld, q, v, a).ok();
  successes += solveInversePosition(model, data, lm, ld, q).ok();
  successes += solveInverseVelocity(model, data, lm, ld, q, v).ok();
  successes += solveInverseAcceleration(model, data, lm, ld, q, v, a).ok();
}

TEST(LoopsNoMalloc, BipedAllFunctionsAndSolvers) {
  using namespace robots;
  const auto model = makeBipedModel();
  auto lm = makeBipedLoopModel(model);
  static BipedData data;
  static BipedLoopData ld;
  Vec<BipedTree::NQ> q0 = bipedStandingConfiguration(), q;
  q0[BipedAnkleIndex::q_motor_a(0)] = 0.2;  // the solvers have work to do
  q0[BipedAnkleIndex::q_motor_b(1)] = -0.1;
  Vec<BipedTree::NV> v = Vec<BipedTree::NV>::Constant(0.1), a = Vec<BipedTree::NV>::Constant(0.2);
  int ok = 0;
  const Scalar pitch[2] = {-0.3, 0.2}, roll[2] = {0.1, -0.2}, rate[2] = {1.0, -1.0};
  long allocs;
  {
    test::NoMallocScope scope;
    exerciseAll(model, data, lm, ld, q0, q, v, a, ok);
    ok += solveBipedAnkleIK(model, data, lm, ld, q, pitch, roll).ok();
    ok += solveBipedAnkleIKVelocity(model, data, lm, ld, q, v, rate, rate).ok();
    // Failure paths too.
    Vec<BipedTree::NQ> qbad = q;
    const Scalar far[2] = {2.0, 2.0};
    ok += solveBipedAnkleIK(model, data, lm, ld, qbad, far, roll).ok();
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(ok, 8);
}

TEST(LoopsNoMalloc, AnkleKneeFourBarAndClosedForm) {
  using A = Ankle2RSS1UStandalone;
  using K = ParallelogramKneeStandalone;
  using FB = test::FourBar;
  const Ankle2RSS1UGeometry ag;
  const ParallelogramKneeGeometry kg;
  const auto am = A::makeModel(ag);
  auto al = A::makeLoops(ag);
  const auto km = K::makeModel(kg);
  auto kl = K::makeLoops(kg);
  const auto fm = FB::makeModel();
  auto fl = FB::makeLoops();
  static A::DataT ad;
  static LoopData<A::Loops> ald;
  static Data<K::Tree> kd;
  static LoopData<K::Loops> kld;
  static Data<FB::Tree> fd;
  static LoopData<FB::Loops> fld;
  const Ankle2RSS1UClosedForm cf(ag);
  Vec<A::Tree::NQ> aq0 = neutral(am), aq;
  aq0[A::q_motor[0]] = 0.3;
  Vec<A::Tree::NV> av = Vec<A::Tree::NV>::Constant(0.1), aa = av;
  Vec<3> kq0(0, 0.5, 0), kq, kv(0, 1, 0), ka(0, 1, 0);
  Vec<3> fq0(0.5, 0, 0), fq, fv(1, 0, 0), fa(1, 0, 0);
  int ok = 0;
  long allocs;
  Eigen::Vector2d th, rates, tau;
  Eigen::Matrix2d J;
  {
    test::NoMallocScope scope;
    exerciseAll(am, ad, al, ald, aq0, aq, av, aa, ok);
    exerciseAll(km, kd, kl, kld, kq0, kq, kv, ka, ok);
    exerciseAll(fm, fd, fl, fld, fq0, fq, fv, fa, ok);
    ok += cf.motorAngles(0.2, -0.1, th);
    ok += cf.jacobian(0.2, -0.1, th, J);
    ok += cf.motorRates(0.2, -0.1, th, Eigen::Vector2d(1, 2), rates);
    ok += cf.serialTorques(0.2, -0.1, th, Eigen::Vector2d(1, 2), tau);
    ok += cf.motorTorques(0.2, -0.1, th, Eigen::Vector2d(1, 2), tau);
    allocs = scope.allocations();
  }
  EXPECT_EQ(allocs, 0);
  EXPECT_GE(ok, 3 * 4 + 5);  // the inverse solves at q0 may legitimately fail for the four-bar
}

}  // namespace
}  // namespace spwbc
