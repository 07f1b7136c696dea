// Loop Jacobians and forward closed-loop kinematics against MuJoCo 2.2.2 on models/biped.xml.
//
// Conventions (looked up by name, never assumed):
//   qpos: free joint [p; w x y z], ball [w x y z]; ours [p; x y z w], [x y z w].
//   qvel: free joint [ṗ (world); ω_b]; ours [ω_b; v_b = Rᵀ ṗ]; everything else identical.
//   v_mj = P v with P = identity except the free-joint block: qvel[0:3] = R v_b, qvel[3:6] = ω_b.
//   A <connect> equality (body1 = rod, anchor (0,0,-L) in the rod frame; body2 = foot, anchor
//   placed at compile time from qpos0 = our neutral configuration) has 3 efc rows: the world
//   velocity of body1's anchor minus body2's, w.r.t. qvel. Ours: φ = foot point - rod end, so
//   J_l = -efc_J P (row blocks of the loop with the same name order).
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <vector>
#include <random>
#include <string>

#include "spwbc/robots/biped_loops.hpp"
#include "test_utils.hpp"

namespace {

using namespace spwbc;
using namespace spwbc::robots;
using spwbc::test::WorstError;
constexpr int NB = BipedTree::NB, NQ = BipedTree::NQ, NV = BipedTree::NV;
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class MujocoLoops : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = std::string(SPWBC_SOURCE_DIR) + "/models/biped.xml";
    char err[1024] = "";
    m_ = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
    ASSERT_NE(m_, nullptr) << "mj_loadXML(" << path << "): " << err;
    d_ = mj_makeData(m_);
    ASSERT_EQ(m_->nq, NQ);
    ASSERT_EQ(m_->nv, NV);
    for (int i = 0; i < NB; ++i) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, model_.names[std::size_t(i)]);
      ASSERT_GE(j, 0) << model_.names[std::size_t(i)];
      qadr_[std::size_t(i)] = m_->jnt_qposadr[j];
      dadr_[std::size_t(i)] = m_->jnt_dofadr[j];
    }
    // Connect equalities by loop name: "l_rod_a" ↔ "l_loop_a", …
    const char* eqNames[4] = {"l_loop_a", "l_loop_b", "r_loop_a", "r_loop_b"};
    for (int l = 0; l < 4; ++l) {
      eq_[l] = mj_name2id(m_, mjOBJ_EQUALITY, eqNames[l]);
      ASSERT_GE(eq_[l], 0) << eqNames[l];
      ASSERT_EQ(m_->eq_type[eq_[l]], mjEQ_CONNECT);
      ASSERT_STREQ(mj_id2name(m_, mjOBJ_BODY, m_->eq_obj1id[eq_[l]]), model_.names[std::size_t(BipedLoops::preds[std::size_t(l)])]);
      ASSERT_STREQ(mj_id2name(m_, mjOBJ_BODY, m_->eq_obj2id[eq_[l]]), model_.names[std::size_t(BipedLoops::succs[std::size_t(l)])]);
    }
    m_->opt.jacobian = mjJAC_DENSE;
    m_->opt.disableflags |= mjDSBL_CONTACT;
  }
  void TearDown() override {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }
  void toMujoco(const Vec<NQ>& q, const Vec<NV>& v) {
    staticFor<NB>([&](auto I) {
      constexpr int i = I;
      using J = typename BipedTree::template JointAt<i>;
      const int qa = qadr_[i], da = dadr_[i], iq = BipedTree::idx_q[i], iv = BipedTree::idx_v[i];
      if constexpr (J::kind == JointKind::FreeFlyer) {
        const Quaternion qu(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]);
        for (int k = 0; k < 3; ++k) d_->qpos[qa + k] = q[iq + k];
        d_->qpos[qa + 3] = qu.w(); d_->qpos[qa + 4] = qu.x(); d_->qpos[qa + 5] = qu.y(); d_->qpos[qa + 6] = qu.z();
        const Vector3 pd = qu.normalized().toRotationMatrix() * v.segment<3>(iv + 3);
        for (int k = 0; k < 3; ++k) { d_->qvel[da + k] = pd[k]; d_->qvel[da + 3 + k] = v[iv + k]; }
      } else if constexpr (J::kind == JointKind::Spherical) {
        d_->qpos[qa] = q[iq + 3]; d_->qpos[qa + 1] = q[iq]; d_->qpos[qa + 2] = q[iq + 1]; d_->qpos[qa + 3] = q[iq + 2];
        for (int k = 0; k < 3; ++k) d_->qvel[da + k] = v[iv + k];
      } else {
        d_->qpos[qa] = q[iq];
        d_->qvel[da] = v[iv];
      }
    });
  }
  void fromMujoco(Vec<NQ>& q) const {
    staticFor<NB>([&](auto I) {
      constexpr int i = I;
      using J = typename BipedTree::template JointAt<i>;
      const int qa = qadr_[i], iq = BipedTree::idx_q[i];
      if constexpr (J::kind == JointKind::FreeFlyer) {
        for (int k = 0; k < 3; ++k) q[iq + k] = d_->qpos[qa + k];
        q[iq + 3] = d_->qpos[qa + 4]; q[iq + 4] = d_->qpos[qa + 5]; q[iq + 5] = d_->qpos[qa + 6]; q[iq + 6] = d_->qpos[qa + 3];
      } else if constexpr (J::kind == JointKind::Spherical) {
        q[iq] = d_->qpos[qa + 1]; q[iq + 1] = d_->qpos[qa + 2]; q[iq + 2] = d_->qpos[qa + 3]; q[iq + 3] = d_->qpos[qa];
      } else {
        q[iq] = d_->qpos[qa];
      }
    });
  }
  /// P: our v → MuJoCo qvel (columns in our order, rows in MuJoCo's).
  MatX mapP(const Vec<NQ>& q) const {
    MatX P = MatX::Zero(NV, NV);
    staticFor<NB>([&](auto I) {
      constexpr int i = I;
      using J = typename BipedTree::template JointAt<i>;
      const int da = dadr_[i], iv = BipedTree::idx_v[i], iq = BipedTree::idx_q[i];
      if constexpr (J::kind == JointKind::FreeFlyer) {
        const Quaternion qu(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]);
        P.block<3, 3>(da, iv + 3) = qu.normalized().toRotationMatrix();
        P.block<3, 3>(da + 3, iv) = Matrix3::Identity();
      } else {
        for (int k = 0; k < J::NV; ++k) P(da + k, iv + k) = 1.0;
      }
    });
    return P;
  }

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  BipedModel model_ = makeBipedModel();
  BipedLoopModel lm_ = makeBipedLoopModel(model_);
  std::array<int, NB> qadr_{}, dadr_{};
  int eq_[4] = {};
};

TEST_F(MujocoLoops, LoopJacobianRowsEqualConnectEfcJ) {
  static BipedData data;
  BipedLoopData ld;
  std::mt19937 rng(spwbc::test::kSeed);
  WorstError wJ("J_l vs -efc_J P (connect rows)"), wPhi("phi vs -efc_pos (connect rows)");
  Vec<NQ> q;
  for (int n = 0; n < 100; ++n) {
    randomConfiguration(model_, rng, q);
    if (n == 0) q = bipedStandingConfiguration();
    toMujoco(q, Vec<NV>::Zero());
    mj_forward(m_, d_);
    computeJointJacobians(model_, data, q);
    computeLoopJacobian(model_, data, lm_, ld);
    const MatX P = mapP(q);
    int found = 0;
    for (int r = 0; r < d_->nefc; ++r) {
      if (d_->efc_type[r] != mjCNSTR_EQUALITY) continue;
      for (int l = 0; l < 4; ++l) {
        if (d_->efc_id[r] != eq_[l]) continue;
        // Rows of one connect are consecutive: x, y, z.
        const int k = found % 3;
        ++found;
        const Eigen::Map<const Eigen::Matrix<double, 1, Eigen::Dynamic>> row(d_->efc_J + std::size_t(r) * std::size_t(NV), NV);
        const Eigen::RowVectorXd mine = -(row * P);
        const int ourRow = BipedLoops::row[std::size_t(l)] + k;
        wJ.add((ld.J.row(ourRow) - mine).cwiseAbs().maxCoeff());
        wPhi.add(std::abs(ld.phi[ourRow] + d_->efc_pos[r]));
      }
    }
    ASSERT_EQ(found, 12);
  }
  EXPECT_LT(wJ.value(), 1e-12);
  EXPECT_LT(wPhi.value(), 1e-12);
}

TEST_F(MujocoLoops, SettledPassiveJointsMatchForwardSolver) {
  // Motors (and the rest of the serial robot) held at a pose every step; MuJoCo's soft connect
  // constraints pull the passive joints (ankle pitch/roll, rods) closed. Gravity off, damping on
  // the passive dofs so that they settle.
  static BipedData data;
  BipedLoopData ld;
  m_->opt.gravity[0] = m_->opt.gravity[1] = m_->opt.gravity[2] = 0;
  for (int k : BipedTree::passive_v) m_->dof_damping[dadr_[std::size_t(BipedTree::bodyOfV(k))] + (k - BipedTree::idx_v[std::size_t(BipedTree::bodyOfV(k))])] = 0.02;
  std::mt19937 rng(spwbc::test::kSeed);
  std::uniform_real_distribution<Scalar> u(-0.35, 0.35);
  WorstError wAng("MuJoCo settled pitch/roll vs forward solver [rad]");
  WorstError wRod("MuJoCo settled rod axes vs forward solver [rad]");
  WorstError wRes("MuJoCo settled |efc_pos| [m]");
  for (int n = 0; n < 10; ++n) {
    Vec<NQ> q0 = bipedStandingConfiguration();
    for (int s = 0; s < 2; ++s) {
      q0[BipedAnkleIndex::q_motor_a(s)] = u(rng);
      q0[BipedAnkleIndex::q_motor_b(s)] = u(rng);
    }
    // Ours, from the neutral passive guess.
    Vec<NQ> qs = q0;
    const LoopSolverResult r = solveForwardPosition(model_, data, lm_, ld, qs);
    ASSERT_TRUE(r.ok()) << to_string(r.status);
    // MuJoCo: from the closed neutral pose, the held motors ramp to their targets over 1 s, then
    // stay there for 6 s while the passive joints settle (damped).
    mj_resetData(m_, d_);
    toMujoco(bipedStandingConfiguration(), Vec<NV>::Zero());
    std::vector<double> hold_q(std::size_t(m_->nq)), start_q(std::size_t(m_->nq));
    for (int i = 0; i < m_->nq; ++i) start_q[std::size_t(i)] = d_->qpos[i];
    auto holdFixed = [&] {
      staticFor<NB>([&](auto I) {
        constexpr int i = I;
        constexpr bool held = BipedTree::kinds[i] == JointKind::FreeFlyer || BipedTree::actuations[i] == Actuation::Actuated;
        if constexpr (held) {
          using J = typename BipedTree::template JointAt<i>;
          constexpr int nqm = J::kind == JointKind::FreeFlyer ? 7 : J::NQ;
          for (int k = 0; k < nqm; ++k) d_->qpos[qadr_[i] + k] = hold_q[std::size_t(qadr_[i] + k)];
          for (int k = 0; k < J::NV; ++k) d_->qvel[dadr_[i] + k] = 0;
        }
      });
    };
    std::vector<double> passive(std::size_t(m_->nq));
    const int ramp = 2000, total = 20000;
    for (int step = 0; step < total; ++step) {
      const double a = step < ramp ? 0.5 - 0.5 * std::cos(M_PI * step / ramp) : 1.0;
      for (int i = 0; i < m_->nq; ++i) passive[std::size_t(i)] = d_->qpos[i];
      std::vector<double> qvel(d_->qvel, d_->qvel + m_->nv);
      toMujoco(q0, Vec<NV>::Zero());  // targets of the held joints
      for (int i = 0; i < m_->nq; ++i) {
        hold_q[std::size_t(i)] = (1 - a) * start_q[std::size_t(i)] + a * d_->qpos[i];
        d_->qpos[i] = passive[std::size_t(i)];
      }
      for (int i = 0; i < m_->nv; ++i) d_->qvel[i] = qvel[std::size_t(i)];
      if (n == 0 && step % 2000 == 0) {
        double mx = 0;
        for (int r2 = 0; r2 < d_->nefc; ++r2) mx = std::max(mx, std::abs(d_->efc_pos[r2]));
        std::printf("step %d a %.3f efc %.3e pitch %.4f motor %.4f\n", step, a, mx, d_->qpos[qadr_[5]], d_->qpos[qadr_[7]]);
      }
      holdFixed();
      mj_step(m_, d_);
    }
    holdFixed();
    mj_forward(m_, d_);
    Vec<NQ> qm;
    fromMujoco(qm);
    for (int s = 0; s < 2; ++s) {
      wAng.add(std::abs(qm[BipedAnkleIndex::q_pitch(s)] - qs[BipedAnkleIndex::q_pitch(s)]));
      wAng.add(std::abs(qm[BipedAnkleIndex::q_roll(s)] - qs[BipedAnkleIndex::q_roll(s)]));
    }
    // Rod axes (the spin about the rod is free in both and not compared).
    forwardKinematics(model_, data, qs);
    std::array<Vector3, 4> axOurs;
    for (int l = 0; l < 4; ++l) axOurs[std::size_t(l)] = data.oMi[std::size_t(BipedLoops::preds[std::size_t(l)])].R.col(2);
    forwardKinematics(model_, data, qm);
    for (int l = 0; l < 4; ++l) {
      const Vector3 axMj = data.oMi[std::size_t(BipedLoops::preds[std::size_t(l)])].R.col(2);
      wRod.add(std::acos(std::clamp(axMj.dot(axOurs[std::size_t(l)]), -1.0, 1.0)));
    }
    for (int r2 = 0; r2 < d_->nefc; ++r2)
      if (d_->efc_type[r2] == mjCNSTR_EQUALITY) wRes.add(std::abs(d_->efc_pos[r2]));
  }
  // MuJoCo's constraints are soft (solref/solimp): the residual decays exponentially, so the
  // comparison is limited by how far it has settled (|efc_pos| printed above).
  EXPECT_LT(wRes.value(), 1e-6);
  EXPECT_LT(wAng.value(), 1e-5);
  EXPECT_LT(wRod.value(), 1e-5);
}

}  // namespace
