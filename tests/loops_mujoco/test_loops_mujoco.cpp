// Loop Jacobians and forward closed-loop kinematics against MuJoCo 2.2.2 on the reference robots'
// MJCFs (typed tests over the biped and the humanoid, mujoco_robots.hpp).
//
// Conventions: the state map of examples/sim/mujoco_state.hpp (v_mj = P v). A <connect> equality
// (body1 = the loop's predecessor, anchor = its closure point; body2 = the successor, anchor placed
// by MuJoCo from qpos0, where the loops are closed) has 3 efc rows: the world velocity of body1's
// anchor minus body2's, w.r.t. qvel. Ours: the translational rows of φ = successor point -
// predecessor point (a spherical closure's 3 rows, a revolute closure's last 3 of 5), so those rows
// of J_l = -efc_J P. The 2 rotational rows of the humanoid's knee (revolute) closures have no
// MuJoCo counterpart (the planar parallelogram needs none); tests/loops checks them against
// finite differences.
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mujoco_robots.hpp"
#include "test_utils.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_loops_mujoco {

namespace {

using namespace spwbc;
using spwbc::test::WorstError;
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <class R>
class MujocoLoops : public ::testing::Test {
 protected:
  using Tree = typename R::Tree;
  using Loops = typename R::Loops;
  static constexpr int NB = Tree::NB, NQ = Tree::NQ, NV = Tree::NV;
  void SetUp() override {
    ASSERT_TRUE(mj.ok()) << mj.error;
    for (int l = 0; l < Loops::NL; ++l) {
      eq_[std::size_t(l)] = mj.equality(lm_, l);
      ASSERT_GE(eq_[std::size_t(l)], 0) << lm_.names[std::size_t(l)];
      ASSERT_EQ(mj.m->eq_type[eq_[std::size_t(l)]], mjEQ_CONNECT);
      ASSERT_EQ(mj.m->eq_obj1id[eq_[std::size_t(l)]], mj.map.body(Loops::preds[std::size_t(l)]));
      ASSERT_EQ(mj.m->eq_obj2id[eq_[std::size_t(l)]], mj.map.body(Loops::succs[std::size_t(l)]));
    }
    mj.m->opt.jacobian = mjJAC_DENSE;
    mj.m->opt.disableflags |= mjDSBL_CONTACT;
  }
  Model<Tree> model_ = R::model();
  LoopModel<Loops> lm_ = R::loops(model_);
  test::MujocoRobot<R> mj{model_};
  std::unique_ptr<Data<Tree>> data_ = std::make_unique<Data<Tree>>();
  std::unique_ptr<LoopData<Loops>> ld_ = std::make_unique<LoopData<Loops>>();
  std::array<int, std::size_t(Loops::NL)> eq_{};
};
TYPED_TEST_SUITE(MujocoLoops, test::ReferenceRobots, test::RobotName);

TYPED_TEST(MujocoLoops, LoopJacobianRowsEqualConnectEfcJ) {
  using R = TypeParam;
  using Tree = typename TestFixture::Tree;
  using Loops = typename TestFixture::Loops;
  constexpr int NQ = Tree::NQ, NV = Tree::NV;
  auto& data = *this->data_;
  auto& ld = *this->ld_;
  const auto& model = this->model_;
  const auto& lm = this->lm_;
  mjModel* m = this->mj.m;
  mjData* d = this->mj.d;
  std::mt19937 rng(spwbc::test::kSeed);
  WorstError wJ("J_l vs -efc_J P (connect rows), random q"), wPhi("phi vs -efc_pos (connect rows), random q");
  WorstError wJc("J_l vs -efc_J P (connect rows), closed q"), wPhic("phi vs -efc_pos, closed q");
  const Vec<NQ> stand = R::stand(model, lm);
  Vec<NQ> q;
  for (int n = 0; n < 200; ++n) {
    // Even samples: anywhere in the joint limits (loops open); odd: random closed configurations
    // around the stand pose (serial joints ±0.3 rad, parallel ones solved, eq. 7).
    const bool closed = n % 2 == 1;
    if (closed) {
      ASSERT_TRUE(test::randomClosedConfiguration(model, data, lm, ld, stand, rng, q)) << n;
    } else {
      randomConfiguration(model, rng, q);
    }
    this->mj.map.toMujoco(q, Vec<NV>::Zero(), d);
    mj_forward(m, d);
    computeJointJacobians(model, data, q);
    computeLoopJacobian(model, data, lm, ld);
    const MatX P = this->mj.map.velocityMap(q);
    int found = 0;
    for (int r = 0; r < d->nefc; ++r) {
      if (d->efc_type[r] != mjCNSTR_EQUALITY) continue;
      for (int l = 0; l < Loops::NL; ++l) {
        if (d->efc_id[r] != this->eq_[std::size_t(l)]) continue;
        // Rows of one connect are consecutive: x, y, z, after the loop's rotational rows in ours.
        const int k = found % 3;
        ++found;
        const Eigen::Map<const Eigen::Matrix<double, 1, Eigen::Dynamic>> row(d->efc_J + std::size_t(r) * std::size_t(NV), NV);
        const Eigen::RowVectorXd mine = -(row * P);
        const int ourRow = Loops::row[std::size_t(l)] + Loops::ncs[std::size_t(l)] - 3 + k;
        (closed ? wJc : wJ).add((ld.J.row(ourRow) - mine).cwiseAbs().maxCoeff());
        (closed ? wPhic : wPhi).add(std::abs(ld.phi[ourRow] + d->efc_pos[r]));
      }
    }
    ASSERT_EQ(found, 3 * Loops::NL);
  }
  // Round-off of point Jacobians of O(1) m lever arms: measured 1e-15 (random) and 5e-16 (closed).
  EXPECT_LT(wJ.value(), 1e-14);
  EXPECT_LT(wPhi.value(), 1e-14);
  EXPECT_LT(wJc.value(), 1e-14);
  EXPECT_LT(wPhic.value(), 1e-14);
}

TYPED_TEST(MujocoLoops, SettledPassiveJointsMatchForwardSolver) {
  // The actuated joints (and the base) held at a pose every step; MuJoCo's <connect> constraints
  // pull the passive joints (biped: ankle pitch/roll, rods; humanoid: also the knee and the
  // coupler) closed. Gravity off, damping (0.2 N·m·s/rad) on the passive dofs so that they settle.
  using R = TypeParam;
  using Tree = typename TestFixture::Tree;
  using Loops = typename TestFixture::Loops;
  constexpr int NB = Tree::NB, NQ = Tree::NQ, NV = Tree::NV;
  auto& data = *this->data_;
  auto& ld = *this->ld_;
  const auto& model = this->model_;
  const auto& lm = this->lm_;
  const auto& map = this->mj.map;
  mjModel* m = this->mj.m;
  mjData* d = this->mj.d;
  m->opt.gravity[0] = m->opt.gravity[1] = m->opt.gravity[2] = 0;
  for (int k : Tree::passive_v) {
    const int b = Tree::bodyOfV(k);
    m->dof_damping[map.dofAdr(b) + (k - Tree::idx_v[std::size_t(b)])] = 0.2;
  }
  const Vec<NQ> stand = R::stand(model, lm);
  std::mt19937 rng(spwbc::test::kSeed);
  std::uniform_real_distribution<Scalar> u(-0.35, 0.35);
  WorstError wAng("MuJoCo settled passive hinges vs forward solver [rad]");
  WorstError wRod("MuJoCo settled rod axes vs forward solver [rad]");
  WorstError wRes("MuJoCo settled |efc_pos| [m]");
  for (int n = 0; n < 10; ++n) {
    Vec<NQ> q0 = stand;
    for (int k : Tree::parallel_v) {  // the motors of the parallel mechanisms
      const int b = Tree::bodyOfV(k);
      if (Tree::actuations[std::size_t(b)] == Actuation::Actuated) q0[Tree::idx_q[std::size_t(b)]] += u(rng);
    }
    // Ours, warm-started from the stand pose's passive values.
    Vec<NQ> qs = q0;
    const LoopSolverResult r = solveForwardPosition(model, data, lm, ld, qs);
    ASSERT_TRUE(r.ok()) << to_string(r.status);
    // MuJoCo: from the closed stand pose, the held joints ramp to their targets over 1 s, then
    // stay there for 9 s while the passive joints settle (damped).
    mj_resetData(m, d);
    map.toMujoco(stand, Vec<NV>::Zero(), d);
    std::vector<double> start_q(d->qpos, d->qpos + m->nq), target_q(std::size_t(m->nq)), hold_q(std::size_t(m->nq));
    {
      std::vector<double> qv(std::size_t(m->nv));
      map.toMujoco(q0, Vec<NV>::Zero(), target_q.data(), qv.data());
    }
    auto holdFixed = [&] {
      for (int i = 0; i < NB; ++i) {
        const auto b = std::size_t(i);
        if (Tree::kinds[b] != JointKind::FreeFlyer && Tree::actuations[b] != Actuation::Actuated) continue;
        const int nqm = Tree::kinds[b] == JointKind::FreeFlyer ? 7 : Tree::nqs[b];
        for (int k = 0; k < nqm; ++k) d->qpos[map.qposAdr(i) + k] = hold_q[std::size_t(map.qposAdr(i) + k)];
        for (int k = 0; k < Tree::nvs[b]; ++k) d->qvel[map.dofAdr(i) + k] = 0;
      }
    };
    const int ramp = 2000, total = 20000;
    for (int step = 0; step < total; ++step) {
      const double a = step < ramp ? 0.5 - 0.5 * std::cos(M_PI * step / ramp) : 1.0;
      for (int i = 0; i < m->nq; ++i)
        hold_q[std::size_t(i)] = (1 - a) * start_q[std::size_t(i)] + a * target_q[std::size_t(i)];
      holdFixed();
      mj_step(m, d);
    }
    holdFixed();
    mj_forward(m, d);
    Vec<NQ> qm;
    Vec<NV> vm;
    map.fromMujoco(d, qm, vm);
    for (int k : Loops::forward_v) {  // the passive loop DoFs: hinges by angle, balls by rod axis
      const int b = Tree::bodyOfV(k);
      if (Tree::kinds[std::size_t(b)] == JointKind::Revolute)
        wAng.add(std::abs(qm[Tree::idx_q[std::size_t(b)]] - qs[Tree::idx_q[std::size_t(b)]]));
    }
    // Rod axes (the spin about the rod is free in both and not compared).
    std::vector<Vector3> axOurs;
    forwardKinematics(model, data, qs);
    for (int i = 0; i < NB; ++i)
      if (Tree::kinds[std::size_t(i)] == JointKind::Spherical) axOurs.push_back(data.oMi[std::size_t(i)].R.col(2));
    forwardKinematics(model, data, qm);
    std::size_t j = 0;
    for (int i = 0; i < NB; ++i)
      if (Tree::kinds[std::size_t(i)] == JointKind::Spherical)
      {  // the angle between the axes, by atan2 (acos loses half the digits near 0)
        const Vector3 a = data.oMi[std::size_t(i)].R.col(2), b = axOurs[j++];
        wRod.add(std::atan2(a.cross(b).norm(), a.dot(b)));
      }
    for (int r2 = 0; r2 < d->nefc; ++r2)
      if (d->efc_type[r2] == mjCNSTR_EQUALITY) wRes.add(std::abs(d->efc_pos[r2]));
  }
  // MuJoCo's constraints are soft (solref/solimp): the residual decays, so the comparison is
  // limited by how far it has settled. Measured after 10 s: |efc_pos| 4e-16 m, hinges 1.1e-12 rad
  // (the humanoid's knee, the slowest to settle), rod axes 8e-13 rad.
  EXPECT_LT(wRes.value(), 5e-15);
  EXPECT_LT(wAng.value(), 1e-11);
  EXPECT_LT(wRod.value(), 1e-11);
}

}  // namespace
}  // namespace test_loops_mujoco
