// Kinematic loops: loop Jacobian J_l, acceleration bias γ (the JDT of Table V), closed-loop FK at
// position / velocity / acceleration level and SPIK, per ankle (an ankle alone) and for the whole
// reference biped. "Warm" solves start from the previous tick's solution with the motors (or the
// pitch/roll targets) moved by 0.005 rad, i.e. 5 rad/s at 1 kHz; "cold" ones from neutral to a
// pose 30° away. The closed-form ankle IK (Zhou & Tsagarakis) runs in the same binary for the ratio.
//
//   bench_loops --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "spwbc/robots/biped_loops.hpp"

namespace {
using namespace spwbc;
using namespace spwbc::robots;
using A = Ankle2RSS1UStandalone;

struct BipedSetup {
  BipedModel model = makeBipedModel();
  BipedLoopModel lm = makeBipedLoopModel(model);
  BipedData data;
  BipedLoopData ld;
  Vec<BipedTree::NQ> q = bipedStandingConfiguration();
  Vec<BipedTree::NV> v = Vec<BipedTree::NV>::Zero(), a = Vec<BipedTree::NV>::Zero();
  BipedSetup() {
    const Scalar pitch[2] = {-0.3, 0.2}, roll[2] = {0.1, -0.15};
    solveBipedAnkleIK(model, data, lm, ld, q, pitch, roll);
    for (int k = 0; k < BipedTree::NV; ++k) v[k] = 0.3 * std::sin(1.0 + k);
    solveForwardVelocity(model, data, lm, ld, q, v);
    for (int k = 0; k < BipedTree::NV; ++k) a[k] = std::cos(2.0 + k);
  }
};
BipedSetup& biped() {
  static BipedSetup s;
  return s;
}

struct AnkleSetup {
  Ankle2RSS1UGeometry geo;
  A::ModelT model = A::makeModel(geo);
  LoopModel<A::Loops> lm = A::makeLoops(geo);
  A::DataT data;
  LoopData<A::Loops> ld;
  Ankle2RSS1UClosedForm cf{geo};
  Vec<A::Tree::NQ> q0 = neutral(model), q = q0;
  Vec<A::Tree::NV> v = Vec<A::Tree::NV>::Zero(), a = Vec<A::Tree::NV>::Zero();
  AnkleSetup() {
    initializeLoopModel(model, data, lm, ld, q0);
    q[A::q_pitch] = -0.3;
    q[A::q_roll] = 0.1;
    solveInversePosition(model, data, lm, ld, q);
    v[A::v_motor[0]] = 2.0;
    v[A::v_motor[1]] = -1.0;
    solveForwardVelocity(model, data, lm, ld, q, v);
    a[A::v_motor[0]] = 10.0;
    a[A::v_motor[1]] = 5.0;
  }
};
AnkleSetup& ankle() {
  static AnkleSetup s;
  return s;
}

// ---------------------------------------------------------------- whole robot
void BM_Biped_LoopJacobian(benchmark::State& st) {
  auto& s = biped();
  computeJointJacobians(s.model, s.data, s.q);
  for (auto _ : st) {
    computeLoopJacobian(s.model, s.data, s.lm, s.ld);
    benchmark::DoNotOptimize(s.ld.J.data());
  }
}
void BM_Biped_LoopBias_JDT(benchmark::State& st) {
  auto& s = biped();
  computeBiasAccelerations(s.model, s.data, s.q, s.v);
  for (auto _ : st) {
    computeLoopBias(s.model, s.data, s.lm, s.ld);
    benchmark::DoNotOptimize(s.ld.gamma.data());
  }
}
void BM_Biped_LoopJacobianPlusBias(benchmark::State& st) {
  auto& s = biped();
  computeJointJacobians(s.model, s.data, s.q);
  computeBiasAccelerations(s.model, s.data, s.q, s.v);
  for (auto _ : st) {
    computeLoopJacobian(s.model, s.data, s.lm, s.ld);
    computeLoopBias(s.model, s.data, s.lm, s.ld);
    benchmark::DoNotOptimize(s.ld.J.data());
    benchmark::DoNotOptimize(s.ld.gamma.data());
  }
}
void BM_Biped_JointJacobians_BiasAcc_LoopJacobian_LoopBias(benchmark::State& st) {
  auto& s = biped();
  for (auto _ : st) {
    computeJointJacobians(s.model, s.data, s.q);
    computeLoopJacobian(s.model, s.data, s.lm, s.ld);
    computeBiasAccelerations(s.model, s.data, s.q, s.v);
    computeLoopBias(s.model, s.data, s.lm, s.ld);
    benchmark::DoNotOptimize(s.ld.gamma.data());
  }
}
void BM_Biped_ForwardPosition_Warm(benchmark::State& st) {
  auto& s = biped();
  const Vec<BipedTree::NQ> qsol = s.q;
  Scalar d = 0.005;
  for (auto _ : st) {
    Vec<BipedTree::NQ> q = qsol;
    for (int side = 0; side < 2; ++side) {
      q[BipedAnkleIndex::q_motor_a(side)] += d;
      q[BipedAnkleIndex::q_motor_b(side)] -= d;
    }
    d = -d;
    auto r = solveForwardPosition(s.model, s.data, s.lm, s.ld, q);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(q.data());
  }
}
void BM_Biped_SPIK_Position_Warm(benchmark::State& st) {
  auto& s = biped();
  const Vec<BipedTree::NQ> qsol = s.q;
  Scalar d = 0.005;
  for (auto _ : st) {
    Vec<BipedTree::NQ> q = qsol;
    const Scalar pitch[2] = {-0.3 + d, 0.2 - d}, roll[2] = {0.1 + d, -0.15 + d};
    d = -d;
    auto r = solveBipedAnkleIK(s.model, s.data, s.lm, s.ld, q, pitch, roll);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(q.data());
  }
}
void BM_Biped_ForwardVelocity(benchmark::State& st) {
  auto& s = biped();
  for (auto _ : st) {
    Vec<BipedTree::NV> v = s.v;
    auto r = solveForwardVelocity(s.model, s.data, s.lm, s.ld, s.q, v);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(v.data());
  }
}
void BM_Biped_ForwardAcceleration(benchmark::State& st) {
  auto& s = biped();
  for (auto _ : st) {
    Vec<BipedTree::NV> a = s.a;
    auto r = solveForwardAcceleration(s.model, s.data, s.lm, s.ld, s.q, s.v, a);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(a.data());
  }
}
void BM_Biped_SPIK_Velocity(benchmark::State& st) {
  auto& s = biped();
  const Scalar pr[2] = {1.0, -0.5}, rr[2] = {0.3, 0.2};
  for (auto _ : st) {
    Vec<BipedTree::NV> v = s.v;
    auto r = solveBipedAnkleIKVelocity(s.model, s.data, s.lm, s.ld, s.q, v, pr, rr);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(v.data());
  }
}

// ---------------------------------------------------------------- one ankle
void BM_Ankle_LoopJacobian(benchmark::State& st) {
  auto& s = ankle();
  computeJointJacobians(s.model, s.data, s.q);
  for (auto _ : st) {
    computeLoopJacobian(s.model, s.data, s.lm, s.ld);
    benchmark::DoNotOptimize(s.ld.J.data());
  }
}
void BM_Ankle_LoopBias_JDT(benchmark::State& st) {
  auto& s = ankle();
  computeBiasAccelerations(s.model, s.data, s.q, s.v);
  for (auto _ : st) {
    computeLoopBias(s.model, s.data, s.lm, s.ld);
    benchmark::DoNotOptimize(s.ld.gamma.data());
  }
}
void BM_Ankle_ForwardPosition_Warm(benchmark::State& st) {
  auto& s = ankle();
  const Vec<A::Tree::NQ> qsol = s.q;
  Scalar d = 0.005;
  for (auto _ : st) {
    Vec<A::Tree::NQ> q = qsol;
    q[A::q_motor[0]] += d;
    q[A::q_motor[1]] -= d;
    d = -d;
    auto r = solveForwardPosition(s.model, s.data, s.lm, s.ld, q);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(q.data());
  }
}
void BM_Ankle_ForwardPosition_Cold(benchmark::State& st) {
  auto& s = ankle();
  Vec<A::Tree::NQ> target = s.q0;
  Eigen::Vector2d th;
  s.cf.motorAngles(-0.52, 0.2, th);
  target[A::q_motor[0]] = th[0];
  target[A::q_motor[1]] = th[1];
  for (auto _ : st) {
    Vec<A::Tree::NQ> q = target;
    auto r = solveForwardPosition(s.model, s.data, s.lm, s.ld, q);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(q.data());
  }
}
void BM_Ankle_ForwardVelocity(benchmark::State& st) {
  auto& s = ankle();
  for (auto _ : st) {
    Vec<A::Tree::NV> v = s.v;
    auto r = solveForwardVelocity(s.model, s.data, s.lm, s.ld, s.q, v);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(v.data());
  }
}
void BM_Ankle_ForwardAcceleration(benchmark::State& st) {
  auto& s = ankle();
  for (auto _ : st) {
    Vec<A::Tree::NV> a = s.a;
    auto r = solveForwardAcceleration(s.model, s.data, s.lm, s.ld, s.q, s.v, a);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(a.data());
  }
}
void BM_Ankle_SPIK_Position_Warm(benchmark::State& st) {
  auto& s = ankle();
  const Vec<A::Tree::NQ> qsol = s.q;
  Scalar d = 0.005;
  for (auto _ : st) {
    Vec<A::Tree::NQ> q = qsol;
    q[A::q_pitch] += d;
    q[A::q_roll] -= d;
    d = -d;
    auto r = solveInversePosition(s.model, s.data, s.lm, s.ld, q);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(q.data());
  }
}
void BM_Ankle_SPIK_Position_Cold(benchmark::State& st) {
  auto& s = ankle();
  for (auto _ : st) {
    Vec<A::Tree::NQ> q = s.q0;
    q[A::q_pitch] = -0.52;
    q[A::q_roll] = 0.2;
    auto r = solveInversePosition(s.model, s.data, s.lm, s.ld, q);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(q.data());
  }
}
void BM_Ankle_SPIK_Velocity(benchmark::State& st) {
  auto& s = ankle();
  for (auto _ : st) {
    Vec<A::Tree::NV> v = Vec<A::Tree::NV>::Zero();
    v[A::v_pitch] = 1.0;
    v[A::v_roll] = -0.5;
    auto r = solveInverseVelocity(s.model, s.data, s.lm, s.ld, s.q, v);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(v.data());
  }
}
void BM_Ankle_ClosedForm_IK_and_Jacobian(benchmark::State& st) {
  auto& s = ankle();
  Scalar d = 0.005;
  for (auto _ : st) {
    Eigen::Vector2d th;
    Eigen::Matrix2d J;
    s.cf.motorAngles(-0.3 + d, 0.1 - d, th);
    s.cf.jacobian(-0.3 + d, 0.1 - d, th, J);
    d = -d;
    benchmark::DoNotOptimize(th.data());
    benchmark::DoNotOptimize(J.data());
  }
}

BENCHMARK(BM_Biped_LoopJacobian);
BENCHMARK(BM_Biped_LoopBias_JDT);
BENCHMARK(BM_Biped_LoopJacobianPlusBias);
BENCHMARK(BM_Biped_JointJacobians_BiasAcc_LoopJacobian_LoopBias);
BENCHMARK(BM_Biped_ForwardPosition_Warm);
BENCHMARK(BM_Biped_ForwardVelocity);
BENCHMARK(BM_Biped_ForwardAcceleration);
BENCHMARK(BM_Biped_SPIK_Position_Warm);
BENCHMARK(BM_Biped_SPIK_Velocity);
BENCHMARK(BM_Ankle_LoopJacobian);
BENCHMARK(BM_Ankle_LoopBias_JDT);
BENCHMARK(BM_Ankle_ForwardPosition_Warm);
BENCHMARK(BM_Ankle_ForwardPosition_Cold);
BENCHMARK(BM_Ankle_ForwardVelocity);
BENCHMARK(BM_Ankle_ForwardAcceleration);
BENCHMARK(BM_Ankle_SPIK_Position_Warm);
BENCHMARK(BM_Ankle_SPIK_Position_Cold);
BENCHMARK(BM_Ankle_SPIK_Velocity);
BENCHMARK(BM_Ankle_ClosedForm_IK_and_Jacobian);
}  // namespace

BENCHMARK_MAIN();
