// Cross-check of spwbc's kinematics and dynamics against MuJoCo 2.2.2 on the reference robots'
// MJCFs (models/biped.xml, models/humanoid.xml, generated from the same Models by tools/): every
// test is a typed test over the robots (mujoco_robots.hpp); the state map is
// examples/sim/mujoco_state.hpp.
//
// Conventions and the map between the two (never assumed: bodies, joints, qpos and dof addresses
// are looked up by name in the loaded mjModel):
//   spwbc q:  free-flyer [p; x y z w], ball [x y z w], hinge angle.   MuJoCo qpos: [p; w x y z], [w x y z].
//   spwbc v:  free-flyer [ω_b; v_b] (body frame, v_b = Rᵀ ṗ), ball ω (child frame), hinge rate.
//   MuJoCo qvel: free joint [ṗ (world); ω_b (body)], ball ω (child frame), hinge rate.
// so v_mj = P(q) v with P = identity except the free-joint block
//   qvel[0:3] = R v_b,   qvel[3:6] = ω_b.
//
// Derivation of the dynamics map. Kinetic energy ½ v_mjᵀ H_mj v_mj = ½ vᵀ (Pᵀ H_mj P) v, hence
//   H_ours = Pᵀ H_mj P.
// Virtual power τ_oursᵀ v = τ_mjᵀ v_mj for every v, hence τ_ours = Pᵀ τ_mj. Differentiating v_mj = P v,
//   v̇_mj = P v̇ + Ṗ v,   Ṗ v = [R [ω_b]× v_b; 0] in the free-joint slots (Ṙ = R [ω_b]×), zero elsewhere.
// MuJoCo's equation of motion τ_mj = H_mj v̇_mj + qfrc_bias then gives
//   τ_ours = Pᵀ (H_mj (P v̇ + Ṗ v) + qfrc_bias) = H_ours v̇ + Pᵀ (qfrc_bias + H_mj Ṗ v),
// i.e.  C + g (ours) = Pᵀ (qfrc_bias + H_mj Ṗ v)  and  RNEA(q, v, v̇) = Pᵀ mj_rne(qacc = P v̇ + Ṗ v).
// Jacobians: J_ours v = J_mj v_mj = J_mj P v, hence J_ours = J_mj P (MuJoCo's mj_jac* are world-axis
// [ṗ of the point] and [ω], i.e. our LocalWorldAligned rows swapped: [jacr; jacp]).
#include <mujoco/mujoco.h>

#include <spwbc/algorithms.hpp>

#include <array>
#include <cstring>
#include <random>
#include <set>
#include <string>

#include "mujoco_robots.hpp"
#include "test_utils.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_mujoco_dynamics {

namespace {

using namespace spwbc;
using spwbc::test::relError;
using spwbc::test::WorstError;

// Both robots agree with MuJoCo to round-off: the worst relative errors measured over all the
// quantities below are 2.4e-15 (humanoid body accelerations) and 1.8e-15 (biped RNEA); a wrong
// axis, inertia or placement gives 1e-2.
constexpr double kTol = 2e-14;
constexpr int kSamples = 100;

using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using VecX = Eigen::VectorXd;

template <class R>
class MujocoDynamics : public ::testing::Test {
 protected:
  using Tree = typename R::Tree;
  using Loops = typename R::Loops;
  static constexpr int NB = Tree::NB, NQ = Tree::NQ, NV = Tree::NV;

  void SetUp() override {
    ASSERT_TRUE(mj.ok()) << mj.error;
    m_ = mj.m;
    d_ = mj.d;
    for (int i = 0; i < NB; ++i) {
      body_[std::size_t(i)] = mj.map.body(i);
      jnt_[std::size_t(i)] = mj.map.joint(i);
    }
    m_->opt.jacobian = mjJAC_DENSE;  // efc_J dense (nefc × nv, row-major)
  }
  /// Equalities and contacts off: the plain tree dynamics that spwbc computes.
  void treeOnly() { m_->opt.disableflags |= mjDSBL_EQUALITY | mjDSBL_CONTACT; }
  void setState(const Vec<NQ>& q, const Vec<NV>& v) { mj.map.toMujoco(q, v, d_); }
  MatX P(const Vec<NQ>& q) const { return mj.map.velocityMap(q); }
  VecX Pdot_v(const Vec<NQ>& q, const Vec<NV>& v) const { return mj.map.velocityMapDotTimes(q, v); }
  MatX fullM() const {
    MatX H(m_->nv, m_->nv);
    mj_fullM(m_, H.data(), d_->qM);
    return H;
  }
  void randomState(std::mt19937& rng, Vec<NQ>& q, Vec<NV>& v, Vec<NV>& a) {
    randomConfiguration(model_, rng, q);
    std::uniform_real_distribution<double> uv(-2.0, 2.0), ua(-10.0, 10.0);
    for (int k = 0; k < NV; ++k) v[k] = uv(rng);
    for (int k = 0; k < NV; ++k) a[k] = ua(rng);
  }

  const Model<Tree> model_ = R::model();
  Data<Tree> data_{model_};
  const LoopModel<Loops> lm_ = R::loops(model_);
  test::MujocoRobot<R> mj{model_};
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::array<int, NB> body_{}, jnt_{};
};
TYPED_TEST_SUITE(MujocoDynamics, test::ReferenceRobots, test::RobotName);

// ---------------------------------------------------------------------------------------------
// The MJCF itself: structure, actuators, contact geometry, equalities, zero passive terms.

TYPED_TEST(MujocoDynamics, ModelStructure) {
  using Tree = typename TestFixture::Tree;
  const auto& model_ = this->model_;
  const mjModel* m_ = this->m_;
  const auto& body_ = this->body_;
  const auto& jnt_ = this->jnt_;
  constexpr int NB = Tree::NB;
  EXPECT_EQ(m_->nbody, NB + 1);
  EXPECT_EQ(m_->njnt, NB);
  EXPECT_DOUBLE_EQ(m_->opt.timestep, 0.0005);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m_->opt.gravity[k], model_.gravity[k]);
  for (int i = 0; i < NB; ++i) {
    const auto b = std::size_t(i);
    const int p = Tree::parents[b];
    EXPECT_EQ(m_->body_parentid[body_[b]], p < 0 ? 0 : body_[std::size_t(p)]) << model_.names[b];
    EXPECT_EQ(m_->body_jntnum[body_[b]], 1) << model_.names[b];
    const int j = jnt_[b];
    switch (Tree::kinds[b]) {
      case JointKind::Revolute: {
        EXPECT_EQ(m_->jnt_type[j], mjJNT_HINGE) << model_.names[b];
        const int iq = Tree::idx_q[b];
        EXPECT_TRUE(m_->jnt_limited[j]) << model_.names[b];
        EXPECT_EQ(m_->jnt_range[2 * j], model_.lowerPositionLimit[iq]) << model_.names[b];
        EXPECT_EQ(m_->jnt_range[2 * j + 1], model_.upperPositionLimit[iq]) << model_.names[b];
        for (int k = 0; k < 3; ++k) EXPECT_EQ(m_->jnt_axis[3 * j + k], model_.axis[b][k]) << model_.names[b];
        break;
      }
      case JointKind::Spherical: EXPECT_EQ(m_->jnt_type[j], mjJNT_BALL) << model_.names[b]; break;
      case JointKind::FreeFlyer: EXPECT_EQ(m_->jnt_type[j], mjJNT_FREE) << model_.names[b]; break;
      case JointKind::Fixed: break;
    }
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m_->jnt_pos[3 * j + k], 0.0);
    EXPECT_EQ(m_->jnt_stiffness[j], 0.0);
    EXPECT_EQ(m_->body_mass[body_[b]], model_.inertia[b].m) << model_.names[b];
  }
  for (int k = 0; k < m_->nv; ++k) {
    EXPECT_EQ(m_->dof_armature[k], 0.0);
    EXPECT_EQ(m_->dof_damping[k], 0.0);
    EXPECT_EQ(m_->dof_frictionloss[k], 0.0);
  }
  EXPECT_NEAR(mj_getTotalmass(m_), model_.totalMass(), 1e-12 * model_.totalMass());
}

TYPED_TEST(MujocoDynamics, ActuatorsOnTheActuatedJointsOnly) {
  using Tree = typename TestFixture::Tree;
  const auto& model_ = this->model_;
  const mjModel* m_ = this->m_;
  ASSERT_EQ(m_->nu, Tree::NV_ACTUATED);
  std::set<int> expected, actual;
  for (int i = 0; i < Tree::NB; ++i)
    if (Tree::actuations[std::size_t(i)] == Actuation::Actuated) expected.insert(this->jnt_[std::size_t(i)]);
  for (int u = 0; u < m_->nu; ++u) {
    ASSERT_EQ(m_->actuator_trntype[u], mjTRN_JOINT);
    const int j = m_->actuator_trnid[2 * u];
    actual.insert(j);
    EXPECT_STREQ(mj_id2name(m_, mjOBJ_ACTUATOR, u), mj_id2name(m_, mjOBJ_JOINT, j));
    const int i = model_.bodyId(mj_id2name(m_, mjOBJ_JOINT, j));
    ASSERT_GE(i, 0);
    const double e = model_.effortLimit[Tree::idx_v[std::size_t(i)]];
    EXPECT_GT(e, 0.0);
    EXPECT_TRUE(m_->actuator_ctrllimited[u]);
    EXPECT_EQ(m_->actuator_ctrlrange[2 * u], -e);
    EXPECT_EQ(m_->actuator_ctrlrange[2 * u + 1], e);
    EXPECT_EQ(m_->actuator_gear[6 * u], 1.0);
    EXPECT_EQ(m_->actuator_gaintype[u], mjGAIN_FIXED);
    EXPECT_EQ(m_->actuator_biastype[u], mjBIAS_NONE);
  }
  EXPECT_EQ(actual, expected);
}

TYPED_TEST(MujocoDynamics, OnlyTheEightFootSpheresCollideWithTheFloor) {
  using R = TypeParam;
  const mjModel* m_ = this->m_;
  mjData* d_ = this->d_;
  const auto geo = R::geometry();
  const int floor = mj_name2id(m_, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  EXPECT_EQ(m_->geom_type[floor], mjGEOM_PLANE);
  std::set<int> spheres;
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < 4; ++k) {
      const std::string name = std::string(side == 0 ? "l_" : "r_") + "foot_" + std::to_string(k);
      const int g = mj_name2id(m_, mjOBJ_GEOM, name.c_str());
      ASSERT_GE(g, 0) << name;
      spheres.insert(g);
      EXPECT_EQ(m_->geom_type[g], mjGEOM_SPHERE);
      EXPECT_EQ(m_->geom_bodyid[g], this->body_[std::size_t(R::kFeet[side])]);
      // The sphere's lowest point along the foot's -z is the sole vertex.
      const double r = m_->geom_size[3 * g];
      const Vector3 lowest(m_->geom_pos[3 * g], m_->geom_pos[3 * g + 1], m_->geom_pos[3 * g + 2] - r);
      EXPECT_LT((lowest - geo.foot_vertices[k]).norm(), 1e-15) << name;
      EXPECT_NEAR(m_->geom_friction[3 * g], geo.friction, 1e-15);
    }
  EXPECT_EQ(spheres.size(), 8u);
  int sphere_geoms = 0, pairs = 0;
  for (int g1 = 0; g1 < m_->ngeom; ++g1) {
    sphere_geoms += m_->geom_type[g1] == mjGEOM_SPHERE;
    for (int g2 = g1 + 1; g2 < m_->ngeom; ++g2) {
      const bool collide = (m_->geom_contype[g1] & m_->geom_conaffinity[g2]) ||
                           (m_->geom_contype[g2] & m_->geom_conaffinity[g1]);
      if (!collide) continue;
      ++pairs;
      const bool ok = (g1 == floor && spheres.count(g2)) || (g2 == floor && spheres.count(g1));
      EXPECT_TRUE(ok) << "unexpected collision pair " << g1 << " " << g2;
    }
  }
  EXPECT_EQ(sphere_geoms, 8);
  EXPECT_EQ(pairs, 8);
  EXPECT_EQ(m_->npair, 0);
  EXPECT_EQ(m_->nexclude, 0);

  // In the stand pose, 1 mm lower: exactly 8 contacts, floor against each sphere, under the vertices.
  const int key = mj_name2id(m_, mjOBJ_KEY, "stand");
  ASSERT_GE(key, 0);
  mj_resetDataKeyframe(m_, d_, key);
  d_->qpos[this->mj.map.qposAdr(0) + 2] -= 1e-3;
  mj_forward(m_, d_);
  EXPECT_EQ(d_->ncon, 8);
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    const int g = con.geom1 == floor ? con.geom2 : con.geom1;
    EXPECT_TRUE(spheres.count(g));
    EXPECT_NEAR(con.dist, -1e-3, 1e-12);
    const double* xp = d_->geom_xpos + 3 * g;
    EXPECT_NEAR(con.pos[0], xp[0], 1e-12);
    EXPECT_NEAR(con.pos[1], xp[1], 1e-12);
  }
}

TYPED_TEST(MujocoDynamics, LoopClosuresAreSatisfiedAtTheStandPose) {
  using R = TypeParam;
  using Tree = typename TestFixture::Tree;
  using Loops = typename TestFixture::Loops;
  constexpr int NV = Tree::NV;
  const mjModel* m_ = this->m_;
  mjData* d_ = this->d_;
  const auto& lm = this->lm_;
  auto& data_ = this->data_;
  ASSERT_EQ(m_->neq, Loops::NL);
  const int key = mj_name2id(m_, mjOBJ_KEY, "stand");
  ASSERT_GE(key, 0);
  const auto q_stand = R::stand(this->model_, lm);

  // qpos0 is the robot's assembly configuration (the root body pos/quat, joints zero), and the
  // keyframe its stand pose, exactly.
  mj_resetData(m_, d_);
  std::vector<double> qpos0(d_->qpos, d_->qpos + m_->nq);
  this->setState(R::qpos0(), Vec<NV>::Zero());
  for (int k = 0; k < m_->nq; ++k) EXPECT_EQ(qpos0[std::size_t(k)], d_->qpos[k]) << "qpos0[" << k << "]";
  this->setState(q_stand, Vec<NV>::Zero());
  for (int k = 0; k < m_->nq; ++k) EXPECT_EQ(m_->key_qpos[key * m_->nq + k], d_->qpos[k]) << "key qpos[" << k << "]";

  mj_resetDataKeyframe(m_, d_, key);
  mj_forward(m_, d_);  // equalities enabled
  forwardKinematics(this->model_, data_, q_stand);
  WorstError w_mj("closure residual at stand (MuJoCo)"), w_ours("closure residual at stand (spwbc)"),
      w_efc("efc_pos of connect rows at stand"), w_anchor("connect anchor2 vs successor closure point");
  auto worldPoint = [&](int b, const Vector3& x) {
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rb(d_->xmat + 9 * b);
    return Vector3(Rb * x + Eigen::Map<const Vector3>(d_->xpos + 3 * b));
  };
  for (int l = 0; l < Loops::NL; ++l) {
    const auto li = std::size_t(l);
    const int pred = Loops::preds[li], succ = Loops::succs[li];
    const int e = this->mj.equality(lm, l);
    ASSERT_GE(e, 0) << lm.names[li];
    EXPECT_EQ(m_->eq_type[e], mjEQ_CONNECT);
    EXPECT_EQ(m_->eq_obj1id[e], this->body_[std::size_t(pred)]);
    EXPECT_EQ(m_->eq_obj2id[e], this->body_[std::size_t(succ)]);
    EXPECT_EQ(m_->eq_solref[mjNREF * e], 0.001);  // the stiff closures are in the MJCF itself
    EXPECT_EQ(m_->eq_solimp[mjNIMP * e], 0.999);
    const Vector3& p_pred = lm.predPlacement[li].p;
    const Vector3& p_succ = lm.succPlacement[li].p;
    const Vector3 anchor1(m_->eq_data[mjNEQDATA * e], m_->eq_data[mjNEQDATA * e + 1], m_->eq_data[mjNEQDATA * e + 2]);
    const Vector3 anchor2(m_->eq_data[mjNEQDATA * e + 3], m_->eq_data[mjNEQDATA * e + 4], m_->eq_data[mjNEQDATA * e + 5]);
    EXPECT_EQ(anchor1, p_pred) << lm.names[li];
    // MuJoCo derives the successor-side anchor from qpos0: it must be the designed closure point.
    w_anchor.add((anchor2 - p_succ).norm());
    w_mj.add((worldPoint(this->body_[std::size_t(pred)], p_pred) - worldPoint(this->body_[std::size_t(succ)], p_succ)).norm());
    w_ours.add((data_.oMi[std::size_t(pred)].actPoint(p_pred) - data_.oMi[std::size_t(succ)].actPoint(p_succ)).norm());
  }
  int connect_rows = 0;
  for (int k = 0; k < d_->nefc; ++k)
    if (d_->efc_type[k] == mjCNSTR_EQUALITY) {
      ++connect_rows;
      w_efc.add(std::abs(d_->efc_pos[k]));
    }
  EXPECT_EQ(connect_rows, 3 * Loops::NL);
  // Biped: closed by construction (measured 1.7e-17); humanoid: the stand pose is solved by the
  // inverse position solver (tolerance 1e-12; measured 1.7e-16 for all four).
  EXPECT_LT(w_anchor.value(), 1e-15);
  EXPECT_LT(w_mj.value(), 2e-15);
  EXPECT_LT(w_ours.value(), 2e-15);
  EXPECT_LT(w_efc.value(), 2e-15);
}

// ---------------------------------------------------------------------------------------------
// Kinematics: body poses, body velocities, Jacobians, centre of mass and its Jacobian.

TYPED_TEST(MujocoDynamics, KinematicsMatchAtRandomConfigurations) {
  using Tree = typename TestFixture::Tree;
  constexpr int NB = Tree::NB, NQ = Tree::NQ, NV = Tree::NV;
  const auto& model_ = this->model_;
  auto& data_ = this->data_;
  const mjModel* m_ = this->m_;
  const mjData* d_ = this->d_;
  this->treeOnly();
  std::mt19937 rng(spwbc::test::kSeed);
  WorstError w_pos("body xpos vs oMi.p"), w_rot("body xmat vs oMi.R"), w_quat("body xquat vs oMi.R"),
      w_vel("body velocity (local) vs mj_objectVelocity"), w_jac("body Jacobian LWA vs mj_jacBody P"),
      w_com("subtree CoM vs subtree_com"), w_jcom("CoM Jacobian vs mj_jacSubtreeCom P"),
      w_mass("subtree mass vs body_subtreemass");
  Vec<NQ> q;
  Vec<NV> v, a;
  MatX jacp(3, m_->nv), jacr(3, m_->nv), Jmj(6, m_->nv);
  Mat<6, NV> J;
  for (int s = 0; s < kSamples; ++s) {
    this->randomState(rng, q, v, a);
    this->setState(q, v);
    mj_forward(m_, this->d_);
    const MatX Pq = this->P(q);
    forwardKinematics(model_, data_, q, v);
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int mb = this->body_[b];
      const Eigen::Map<const Vector3> xpos(d_->xpos + 3 * mb);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(d_->xmat + 9 * mb);
      const Quaternion xq(d_->xquat[4 * mb], d_->xquat[4 * mb + 1], d_->xquat[4 * mb + 2], d_->xquat[4 * mb + 3]);
      const Quaternion oq(data_.oMi[b].R);
      w_pos.add(relError(data_.oMi[b].p, xpos));
      w_rot.add(relError(data_.oMi[b].R, Matrix3(xmat)));
      w_quat.add(std::min((oq.coeffs() - xq.coeffs()).norm(), (oq.coeffs() + xq.coeffs()).norm()));
      mjtNum vel[6];  // [ω; v] of the body origin (mjOBJ_XBODY: body frame, not the inertial frame), body axes
      mj_objectVelocity(m_, d_, mjOBJ_XBODY, mb, vel, 1);
      w_vel.add(relError(data_.v[b], Eigen::Map<const Vector6>(vel)));
    }
    computeJointJacobians(model_, data_, q);
    for (int i = 0; i < NB; ++i) {
      getFrameJacobian(model_, data_, i, SE3(), ReferenceFrame::LocalWorldAligned, J);
      mj_jacBody(m_, d_, jacp.data(), jacr.data(), this->body_[std::size_t(i)]);
      Jmj << jacr, jacp;
      w_jac.add(relError(J, Jmj * Pq));
    }
    const Vector3 com = jacobianCenterOfMass(model_, data_, q);
    w_com.add(relError(com, Eigen::Map<const Vector3>(d_->subtree_com)));  // world body: whole robot
    for (int i = 0; i < NB; ++i) {
      const int mb = this->body_[std::size_t(i)];
      w_com.add(relError(data_.com[std::size_t(i)], Eigen::Map<const Vector3>(d_->subtree_com + 3 * mb)));
      w_mass.add(std::abs(data_.mass[std::size_t(i)] - m_->body_subtreemass[mb]) / std::max(1.0, m_->body_subtreemass[mb]));
    }
    mj_jacSubtreeCom(m_, this->d_, jacp.data(), this->body_[0]);
    w_jcom.add(relError(data_.Jcom, jacp * Pq));
  }
  for (const WorstError* w : {&w_pos, &w_rot, &w_quat, &w_vel, &w_jac, &w_com, &w_jcom, &w_mass})
    EXPECT_LE(w->value(), kTol);
  EXPECT_NEAR(totalMass(model_), mj_getTotalmass(m_), 1e-12 * mj_getTotalmass(m_));
}

// ---------------------------------------------------------------------------------------------
// Dynamics: H (CRBA), C + g (non-linear effects) and RNEA with a non-zero v̇.

TYPED_TEST(MujocoDynamics, DynamicsMatchAtRandomStates) {
  using Tree = typename TestFixture::Tree;
  constexpr int NB = Tree::NB, NQ = Tree::NQ, NV = Tree::NV;
  const auto& model_ = this->model_;
  auto& data_ = this->data_;
  const mjModel* m_ = this->m_;
  mjData* d_ = this->d_;
  this->treeOnly();
  std::mt19937 rng(spwbc::test::kSeed + 1);
  WorstError w_H("H vs Pt fullM P"), w_nle("C+g vs Pt (qfrc_bias + H_mj Pdot v)"),
      w_g("g vs Pt qfrc_bias (v = 0)"), w_rnea("RNEA vs Pt mj_rne(qacc = P a + Pdot v)"),
      w_acc("body acceleration vs mj_objectAcceleration");
  Vec<NQ> q;
  Vec<NV> v, a;
  VecX res(m_->nv);
  for (int s = 0; s < kSamples; ++s) {
    this->randomState(rng, q, v, a);
    const MatX Pq = this->P(q);
    const VecX pdv = this->Pdot_v(q, v);

    // Gravity alone (v = 0).
    this->setState(q, Vec<NV>::Zero());
    mj_forward(m_, d_);
    computeGeneralizedGravity(model_, data_, q);
    w_g.add(relError(data_.g, Pq.transpose() * Eigen::Map<const VecX>(d_->qfrc_bias, m_->nv)));

    this->setState(q, v);
    mj_forward(m_, d_);
    const MatX Hmj = this->fullM();
    crba(model_, data_, q);
    w_H.add(relError(data_.M, Pq.transpose() * Hmj * Pq));

    nonLinearEffects(model_, data_, q, v);
    const VecX bias = Eigen::Map<const VecX>(d_->qfrc_bias, m_->nv) + Hmj * pdv;
    w_nle.add(relError(data_.nle, Pq.transpose() * bias));

    // mj_forward computed qacc from the (zero) forces; overwrite it with the MuJoCo image of v̇.
    Eigen::Map<VecX>(d_->qacc, m_->nv) = Pq * a + pdv;
    mj_rne(m_, d_, 1, res.data());
    rnea(model_, data_, q, v, a);
    w_rnea.add(relError(data_.tau, Pq.transpose() * res));

    // Body accelerations at the same qacc. mj_rnePostConstraint fills cacc (which starts from
    // -gravity at the world body); mj_objectAcceleration(local) returns [ω̇; classical p̈ - Rᵀ g]
    // of the body origin in body axes. Ours: data.a is the spatial acceleration in body axes, the
    // classical linear acceleration is a_lin + ω × v_lin.
    mj_rnePostConstraint(m_, d_);
    forwardKinematics(model_, data_, q, v, a);
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      mjtNum acc[6];
      mj_objectAcceleration(m_, d_, mjOBJ_XBODY, this->body_[b], acc, 1);
      Motion expected = data_.a[b];
      expected.template tail<3>() += data_.v[b].template head<3>().cross(data_.v[b].template tail<3>()) -
                                     data_.oMi[b].R.transpose() * model_.gravity;
      w_acc.add(relError(expected, Eigen::Map<const Vector6>(acc)));
    }
  }
  for (const WorstError* w : {&w_H, &w_nle, &w_g, &w_rnea, &w_acc}) EXPECT_LE(w->value(), kTol);
}

// ---------------------------------------------------------------------------------------------
// The <connect> rows MuJoCo builds (efc_pos, efc_J) equal the spwbc point residuals and point
// Jacobians at random (not assembled) configurations: the reference for the loops layer.

TYPED_TEST(MujocoDynamics, ConnectRowsMatchPointJacobians) {
  using Tree = typename TestFixture::Tree;
  using Loops = typename TestFixture::Loops;
  constexpr int NQ = Tree::NQ, NV = Tree::NV;
  const auto& model_ = this->model_;
  auto& data_ = this->data_;
  const auto& lm = this->lm_;
  const mjModel* m_ = this->m_;
  mjData* d_ = this->d_;
  this->m_->opt.disableflags |= mjDSBL_CONTACT;  // equalities on
  std::mt19937 rng(spwbc::test::kSeed + 2);
  WorstError w_pos("connect efc_pos vs spwbc point residual"), w_J("connect efc_J P vs spwbc Jp1 - Jp2");
  Vec<NQ> q;
  Vec<NV> v, a;
  Mat<3, NV> J1, J2;
  for (int s = 0; s < kSamples; ++s) {
    this->randomState(rng, q, v, a);
    this->setState(q, v);
    mj_forward(m_, d_);
    const MatX Pq = this->P(q);
    computeJointJacobians(model_, data_, q);
    Eigen::Map<const MatX> efcJ(d_->efc_J, d_->nefc, m_->nv);
    int found = 0;
    for (int l = 0; l < Loops::NL; ++l) {
      const auto li = std::size_t(l);
      const int pred = Loops::preds[li], succ = Loops::succs[li];
      const int e = this->mj.equality(lm, l);
      const Vector3& p1 = lm.predPlacement[li].p;
      const Vector3& p2 = lm.succPlacement[li].p;
      int row = -1;
      for (int k = 0; k < d_->nefc; ++k)
        if (d_->efc_type[k] == mjCNSTR_EQUALITY && d_->efc_id[k] == e) { row = k; break; }
      ASSERT_GE(row, 0) << lm.names[li];
      ++found;
      const Vector3 res = data_.oMi[std::size_t(pred)].actPoint(p1) - data_.oMi[std::size_t(succ)].actPoint(p2);
      w_pos.add(relError(res, Vector3(d_->efc_pos[row], d_->efc_pos[row + 1], d_->efc_pos[row + 2])));
      getPointJacobian(model_, data_, pred, p1, J1);
      getPointJacobian(model_, data_, succ, p2, J2);
      w_J.add(relError(Mat<3, NV>(J1 - J2), MatX(efcJ.middleRows(row, 3) * Pq)));
    }
    EXPECT_EQ(found, Loops::NL);
  }
  EXPECT_LE(w_pos.value(), kTol);
  EXPECT_LE(w_J.value(), kTol);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// computeAllTerms: the one-pass fill of a tick (placements, joint Jacobians, velocities, bias
// accelerations, C + g, H) against MuJoCo at the same states.

TYPED_TEST(MujocoDynamics, AllTermsMatchAtRandomStates) {
  using Tree = typename TestFixture::Tree;
  constexpr int NB = Tree::NB, NQ = Tree::NQ, NV = Tree::NV;
  const auto& model_ = this->model_;
  auto& data_ = this->data_;
  const mjModel* m_ = this->m_;
  mjData* d_ = this->d_;
  const auto& body_ = this->body_;
  this->treeOnly();
  std::mt19937 rng(spwbc::test::kSeed + 3);
  WorstError w_H("computeAllTerms H vs Pt fullM P"), w_nle("computeAllTerms C+g vs Pt (qfrc_bias + H_mj Pdot v)"),
      w_pos("computeAllTerms oMi vs xpos, xmat"), w_vel("computeAllTerms v vs mj_objectVelocity"),
      w_jac("computeAllTerms body Jacobian LWA vs mj_jacBody P"),
      w_acc("computeAllTerms J̇v (LWA) vs mj_objectAcceleration at qacc = Pdot v");
  Vec<NQ> q;
  Vec<NV> v, a;
  MatX jacp(3, m_->nv), jacr(3, m_->nv), Jmj(6, m_->nv);
  Mat<6, NV> J;
  for (int s = 0; s < kSamples; ++s) {
    this->randomState(rng, q, v, a);
    const MatX Pq = this->P(q);
    const VecX pdv = this->Pdot_v(q, v);
    this->setState(q, v);
    mj_forward(this->m_, d_);
    const MatX Hmj = this->fullM();
    // v̇ = 0 in our coordinates is qacc = Ṗ v in MuJoCo's: the bias accelerations.
    Eigen::Map<VecX>(d_->qacc, m_->nv) = pdv;
    mj_rnePostConstraint(this->m_, d_);

    computeAllTerms(model_, data_, q, v);
    w_H.add(relError(data_.M, Pq.transpose() * Hmj * Pq));
    w_nle.add(relError(data_.nle, Pq.transpose() * (Eigen::Map<const VecX>(d_->qfrc_bias, m_->nv) + Hmj * pdv)));
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int mb = body_[b];
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(d_->xmat + 9 * mb);
      w_pos.add(relError(data_.oMi[b].p, Eigen::Map<const Vector3>(d_->xpos + 3 * mb)));
      w_pos.add(relError(data_.oMi[b].R, Matrix3(xmat)));
      mjtNum vel[6], acc[6];
      mj_objectVelocity(m_, d_, mjOBJ_XBODY, mb, vel, 1);
      w_vel.add(relError(data_.v[b], Eigen::Map<const Vector6>(vel)));
      getFrameJacobian(model_, data_, i, SE3(), ReferenceFrame::LocalWorldAligned, J);
      mj_jacBody(m_, d_, jacp.data(), jacr.data(), mb);
      Jmj << jacr, jacp;
      w_jac.add(relError(J, Jmj * Pq));
      // mj_objectAcceleration(local): [ω̇; p̈ - Rᵀ g] in body axes; ours (LWA): [ω̇; p̈] in world axes.
      mj_objectAcceleration(m_, d_, mjOBJ_XBODY, mb, acc, 1);
      const Matrix3& R = data_.oMi[b].R;
      Motion expected;
      expected.head<3>() = R * Eigen::Map<const Vector3>(acc);
      expected.tail<3>() = R * Eigen::Map<const Vector3>(acc + 3) + model_.gravity;
      w_acc.add(relError(frameBiasAcceleration(model_, data_, i, SE3(), ReferenceFrame::LocalWorldAligned), expected));
    }
  }
  // Measured (g++-12 Release, 100 states): worst 6.9e-15 (J̇v), the rest <= 1.5e-15; 1e-13 leaves ~10x
  // and holds the issue's "no accuracy loss, <= 1e-12" claim.
  for (const WorstError* w : {&w_H, &w_nle, &w_pos, &w_vel, &w_jac, &w_acc}) EXPECT_LE(w->value(), 1e-13);
}
}  // namespace test_mujoco_dynamics
