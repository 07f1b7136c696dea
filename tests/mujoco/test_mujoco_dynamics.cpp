// Cross-check of spwbc's kinematics and dynamics against MuJoCo 2.2.2 on models/biped.xml (the
// MJCF generated from the same Model by tools/spwbc_biped_mjcf).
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
#include <spwbc/robots/biped.hpp>

#include <array>
#include <cstring>
#include <random>
#include <set>
#include <string>

#include "test_utils.hpp"

namespace {

using namespace spwbc;
using robots::BipedTree;
using spwbc::test::relError;
using spwbc::test::WorstError;

constexpr int NB = BipedTree::NB, NQ = BipedTree::NQ, NV = BipedTree::NV;
constexpr double kTol = 1e-9;
constexpr int kSamples = 100;

using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using VecX = Eigen::VectorXd;

std::string modelPath() { return std::string(SPWBC_SOURCE_DIR) + "/models/biped.xml"; }

class MujocoBiped : public ::testing::Test {
 protected:
  void SetUp() override {
    char err[1024] = "";
    m_ = mj_loadXML(modelPath().c_str(), nullptr, err, sizeof(err));
    ASSERT_NE(m_, nullptr) << "mj_loadXML(" << modelPath() << "): " << err;
    d_ = mj_makeData(m_);
    ASSERT_EQ(m_->nq, NQ);
    ASSERT_EQ(m_->nv, NV);
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      body_[b] = mj_name2id(m_, mjOBJ_BODY, model_.names[b]);
      ASSERT_GE(body_[b], 1) << "no MuJoCo body named " << model_.names[b];
      jnt_[b] = mj_name2id(m_, mjOBJ_JOINT, model_.names[b]);
      ASSERT_GE(jnt_[b], 0) << "no MuJoCo joint named " << model_.names[b];
      ASSERT_EQ(m_->jnt_bodyid[jnt_[b]], body_[b]);
      qadr_[b] = m_->jnt_qposadr[jnt_[b]];
      dadr_[b] = m_->jnt_dofadr[jnt_[b]];
    }
    m_->opt.jacobian = mjJAC_DENSE;  // efc_J dense (nefc × nv, row-major)
  }
  void TearDown() override {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }
  /// Equalities and contacts off: the plain tree dynamics that spwbc computes.
  void treeOnly() { m_->opt.disableflags |= mjDSBL_EQUALITY | mjDSBL_CONTACT; }

  void setState(const Vec<NQ>& q, const Vec<NV>& v) {
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int iq = BipedTree::idx_q[b], iv = BipedTree::idx_v[b], a = qadr_[b], dv = dadr_[b];
      switch (BipedTree::kinds[b]) {
        case JointKind::Revolute:
          d_->qpos[a] = q[iq];
          d_->qvel[dv] = v[iv];
          break;
        case JointKind::Spherical:
          d_->qpos[a] = q[iq + 3];
          for (int k = 0; k < 3; ++k) d_->qpos[a + 1 + k] = q[iq + k];
          for (int k = 0; k < 3; ++k) d_->qvel[dv + k] = v[iv + k];
          break;
        case JointKind::FreeFlyer: {
          for (int k = 0; k < 3; ++k) d_->qpos[a + k] = q[iq + k];
          d_->qpos[a + 3] = q[iq + 6];
          for (int k = 0; k < 3; ++k) d_->qpos[a + 4 + k] = q[iq + 3 + k];
          const Vector3 pdot = rotation0(q) * v.segment<3>(iv + 3);
          for (int k = 0; k < 3; ++k) d_->qvel[dv + k] = pdot[k];
          for (int k = 0; k < 3; ++k) d_->qvel[dv + 3 + k] = v[iv + k];
          break;
        }
        case JointKind::Fixed: break;
      }
    }
  }
  static Matrix3 rotation0(const Vec<NQ>& q) {
    return Quaternion(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
  }
  /// v_mj = P v.
  MatX P(const Vec<NQ>& q) const {
    MatX P = MatX::Zero(m_->nv, NV);
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int iv = BipedTree::idx_v[b], dv = dadr_[b];
      switch (BipedTree::kinds[b]) {
        case JointKind::Revolute: P(dv, iv) = 1; break;
        case JointKind::Spherical: P.block<3, 3>(dv, iv).setIdentity(); break;
        case JointKind::FreeFlyer:
          P.block<3, 3>(dv, iv + 3) = rotation0(q);
          P.block<3, 3>(dv + 3, iv).setIdentity();
          break;
        case JointKind::Fixed: break;
      }
    }
    return P;
  }
  /// Ṗ v: R (ω_b × v_b) in the free joint's linear slots.
  VecX Pdot_v(const Vec<NQ>& q, const Vec<NV>& v) const {
    VecX r = VecX::Zero(m_->nv);
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      if (BipedTree::kinds[b] != JointKind::FreeFlyer) continue;
      const int iv = BipedTree::idx_v[b];
      r.segment<3>(dadr_[b]) = rotation0(q) * v.segment<3>(iv).cross(v.segment<3>(iv + 3));
    }
    return r;
  }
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

  const robots::BipedModel model_ = robots::makeBipedModel();
  robots::BipedData data_{model_};
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::array<int, NB> body_{}, jnt_{}, qadr_{}, dadr_{};
};

// ---------------------------------------------------------------------------------------------
// The MJCF itself: structure, actuators, contact geometry, equalities, zero passive terms.

TEST_F(MujocoBiped, ModelStructure) {
  EXPECT_EQ(m_->nbody, NB + 1);
  EXPECT_EQ(m_->njnt, NB);
  EXPECT_DOUBLE_EQ(m_->opt.timestep, 0.0005);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m_->opt.gravity[k], model_.gravity[k]);
  for (int i = 0; i < NB; ++i) {
    const auto b = std::size_t(i);
    const int p = BipedTree::parents[b];
    EXPECT_EQ(m_->body_parentid[body_[b]], p < 0 ? 0 : body_[std::size_t(p)]) << model_.names[b];
    EXPECT_EQ(m_->body_jntnum[body_[b]], 1) << model_.names[b];
    const int j = jnt_[b];
    switch (BipedTree::kinds[b]) {
      case JointKind::Revolute: {
        EXPECT_EQ(m_->jnt_type[j], mjJNT_HINGE) << model_.names[b];
        const int iq = BipedTree::idx_q[b];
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

TEST_F(MujocoBiped, ActuatorsOnTheTwelveActuatedJoints) {
  ASSERT_EQ(m_->nu, 12);
  ASSERT_EQ(BipedTree::NV_ACTUATED, 12);
  std::set<int> expected, actual;
  for (int i = 0; i < NB; ++i)
    if (BipedTree::actuations[std::size_t(i)] == Actuation::Actuated) expected.insert(jnt_[std::size_t(i)]);
  for (int u = 0; u < m_->nu; ++u) {
    ASSERT_EQ(m_->actuator_trntype[u], mjTRN_JOINT);
    const int j = m_->actuator_trnid[2 * u];
    actual.insert(j);
    const int i = model_.bodyId(mj_id2name(m_, mjOBJ_JOINT, j));
    ASSERT_GE(i, 0);
    const double e = model_.effortLimit[BipedTree::idx_v[std::size_t(i)]];
    EXPECT_GT(e, 0.0);
    EXPECT_TRUE(m_->actuator_ctrllimited[u]);
    EXPECT_EQ(m_->actuator_ctrlrange[2 * u], -e);
    EXPECT_EQ(m_->actuator_ctrlrange[2 * u + 1], e);
    EXPECT_EQ(m_->actuator_gear[6 * u], 1.0);
    EXPECT_EQ(m_->actuator_gaintype[u], mjGAIN_FIXED);
    EXPECT_EQ(m_->actuator_biastype[u], mjBIAS_NONE);
  }
  EXPECT_EQ(actual, expected);
  for (int side = 0; side < 2; ++side)
    for (const char* n : {"hip_yaw", "hip_roll", "hip_pitch", "knee", "motor_a", "motor_b"}) {
      const std::string name = std::string(side == 0 ? "l_" : "r_") + n;
      EXPECT_GE(mj_name2id(m_, mjOBJ_ACTUATOR, name.c_str()), 0) << name;
    }
}

TEST_F(MujocoBiped, OnlyTheEightFootSpheresCollideWithTheFloor) {
  const auto geo = robots::bipedGeometry();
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
      EXPECT_EQ(m_->geom_bodyid[g], body_[std::size_t(robots::BipedBodies::foot[side])]);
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
  d_->qpos[qadr_[0] + 2] -= 1e-3;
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

TEST_F(MujocoBiped, LoopClosuresAreSatisfiedAtTheStandPose) {
  const auto geo = robots::bipedGeometry();
  using B = robots::BipedBodies;
  ASSERT_EQ(m_->neq, 4);
  const int key = mj_name2id(m_, mjOBJ_KEY, "stand");
  ASSERT_GE(key, 0);
  const Vec<NQ> q_stand = robots::bipedStandingConfiguration();

  // qpos0 (the body pos of the free joint) and the keyframe are both the stand pose.
  mj_resetData(m_, d_);
  std::vector<double> qpos0(d_->qpos, d_->qpos + m_->nq);
  setState(q_stand, Vec<NV>::Zero());
  for (int k = 0; k < m_->nq; ++k) EXPECT_EQ(qpos0[std::size_t(k)], d_->qpos[k]) << "qpos0[" << k << "]";
  for (int k = 0; k < m_->nq; ++k) EXPECT_EQ(m_->key_qpos[key * m_->nq + k], d_->qpos[k]) << "key qpos[" << k << "]";

  mj_resetDataKeyframe(m_, d_, key);
  mj_forward(m_, d_);  // equalities enabled
  forwardKinematics(model_, data_, q_stand);
  WorstError w_mj("closure residual at stand (MuJoCo)"), w_ours("closure residual at stand (spwbc)"),
      w_efc("efc_pos of connect rows at stand");
  for (int side = 0; side < 2; ++side)
    for (int r = 0; r < 2; ++r) {
      const int rod = r == 0 ? B::rod_a[side] : B::rod_b[side], foot = B::foot[side];
      const std::string name = std::string(side == 0 ? "l_" : "r_") + "loop_" + (r == 0 ? "a" : "b");
      const int e = mj_name2id(m_, mjOBJ_EQUALITY, name.c_str());
      ASSERT_GE(e, 0) << name;
      EXPECT_EQ(m_->eq_type[e], mjEQ_CONNECT);
      EXPECT_EQ(m_->eq_obj1id[e], body_[std::size_t(rod)]);
      EXPECT_EQ(m_->eq_obj2id[e], body_[std::size_t(foot)]);
      const Vector3 tip(0, 0, -geo.ankle[side].rod_length[r]);
      const Vector3 anchor1(m_->eq_data[mjNEQDATA * e], m_->eq_data[mjNEQDATA * e + 1], m_->eq_data[mjNEQDATA * e + 2]);
      const Vector3 anchor2(m_->eq_data[mjNEQDATA * e + 3], m_->eq_data[mjNEQDATA * e + 4], m_->eq_data[mjNEQDATA * e + 5]);
      EXPECT_EQ(anchor1, tip) << name;
      // MuJoCo derives the foot-side anchor from qpos0: it must be the designed attachment point.
      EXPECT_LT((anchor2 - geo.ankle[side].foot_attach[r]).norm(), 1e-12) << name;
      auto worldPoint = [&](int b, const Vector3& x) {
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d_->xmat + 9 * b);
        return Vector3(R * x + Eigen::Map<const Vector3>(d_->xpos + 3 * b));
      };
      w_mj.add((worldPoint(body_[std::size_t(rod)], tip) - worldPoint(body_[std::size_t(foot)], geo.ankle[side].foot_attach[r])).norm());
      w_ours.add((data_.oMi[std::size_t(rod)].actPoint(tip) - data_.oMi[std::size_t(foot)].actPoint(geo.ankle[side].foot_attach[r])).norm());
    }
  int connect_rows = 0;
  for (int k = 0; k < d_->nefc; ++k)
    if (d_->efc_type[k] == mjCNSTR_EQUALITY) {
      ++connect_rows;
      w_efc.add(std::abs(d_->efc_pos[k]));
    }
  EXPECT_EQ(connect_rows, 12);
  EXPECT_LT(w_mj.value(), 1e-12);
  EXPECT_LT(w_ours.value(), 1e-12);
  EXPECT_LT(w_efc.value(), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Kinematics: body poses, body velocities, Jacobians, centre of mass and its Jacobian.

TEST_F(MujocoBiped, KinematicsMatchAtRandomConfigurations) {
  treeOnly();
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
    randomState(rng, q, v, a);
    setState(q, v);
    mj_forward(m_, d_);
    const MatX Pq = P(q);
    forwardKinematics(model_, data_, q, v);
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int mb = body_[b];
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
      const auto b = std::size_t(i);
      getFrameJacobian(model_, data_, i, SE3(), ReferenceFrame::LocalWorldAligned, J);
      mj_jacBody(m_, d_, jacp.data(), jacr.data(), body_[b]);
      Jmj << jacr, jacp;
      w_jac.add(relError(J, Jmj * Pq));
    }
    const Vector3 com = jacobianCenterOfMass(model_, data_, q);
    w_com.add(relError(com, Eigen::Map<const Vector3>(d_->subtree_com)));  // world body: whole robot
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      w_com.add(relError(data_.com[b], Eigen::Map<const Vector3>(d_->subtree_com + 3 * body_[b])));
      w_mass.add(std::abs(data_.mass[b] - m_->body_subtreemass[body_[b]]) / std::max(1.0, m_->body_subtreemass[body_[b]]));
    }
    mj_jacSubtreeCom(m_, d_, jacp.data(), body_[0]);
    w_jcom.add(relError(data_.Jcom, jacp * Pq));
  }
  for (const WorstError* w : {&w_pos, &w_rot, &w_quat, &w_vel, &w_jac, &w_com, &w_jcom, &w_mass})
    EXPECT_LE(w->value(), kTol);
  EXPECT_NEAR(totalMass(model_), mj_getTotalmass(m_), 1e-12 * mj_getTotalmass(m_));
}

// ---------------------------------------------------------------------------------------------
// Dynamics: H (CRBA), C + g (non-linear effects) and RNEA with a non-zero v̇.

TEST_F(MujocoBiped, DynamicsMatchAtRandomStates) {
  treeOnly();
  std::mt19937 rng(spwbc::test::kSeed + 1);
  WorstError w_H("H vs Pt fullM P"), w_nle("C+g vs Pt (qfrc_bias + H_mj Pdot v)"),
      w_g("g vs Pt qfrc_bias (v = 0)"), w_rnea("RNEA vs Pt mj_rne(qacc = P a + Pdot v)"),
      w_acc("body acceleration vs mj_objectAcceleration");
  Vec<NQ> q;
  Vec<NV> v, a;
  VecX res(m_->nv);
  for (int s = 0; s < kSamples; ++s) {
    randomState(rng, q, v, a);
    const MatX Pq = P(q);
    const VecX pdv = Pdot_v(q, v);

    // Gravity alone (v = 0).
    setState(q, Vec<NV>::Zero());
    mj_forward(m_, d_);
    computeGeneralizedGravity(model_, data_, q);
    w_g.add(relError(data_.g, Pq.transpose() * Eigen::Map<const VecX>(d_->qfrc_bias, m_->nv)));

    setState(q, v);
    mj_forward(m_, d_);
    const MatX Hmj = fullM();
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
      mj_objectAcceleration(m_, d_, mjOBJ_XBODY, body_[b], acc, 1);
      Motion expected = data_.a[b];
      expected.tail<3>() += data_.v[b].head<3>().cross(data_.v[b].tail<3>()) -
                            data_.oMi[b].R.transpose() * model_.gravity;
      w_acc.add(relError(expected, Eigen::Map<const Vector6>(acc)));
    }
  }
  for (const WorstError* w : {&w_H, &w_nle, &w_g, &w_rnea, &w_acc}) EXPECT_LE(w->value(), kTol);
}

// ---------------------------------------------------------------------------------------------
// The <connect> rows MuJoCo builds (efc_pos, efc_J) equal the spwbc point residuals and point
// Jacobians at random (not assembled) configurations: the reference for the loops layer.

TEST_F(MujocoBiped, ConnectRowsMatchPointJacobians) {
  m_->opt.disableflags |= mjDSBL_CONTACT;  // equalities on
  const auto geo = robots::bipedGeometry();
  using B = robots::BipedBodies;
  std::mt19937 rng(spwbc::test::kSeed + 2);
  WorstError w_pos("connect efc_pos vs spwbc point residual"), w_J("connect efc_J P vs spwbc Jp1 - Jp2");
  Vec<NQ> q;
  Vec<NV> v, a;
  Mat<3, NV> J1, J2;
  for (int s = 0; s < kSamples; ++s) {
    randomState(rng, q, v, a);
    setState(q, v);
    mj_forward(m_, d_);
    const MatX Pq = P(q);
    computeJointJacobians(model_, data_, q);
    Eigen::Map<const MatX> efcJ(d_->efc_J, d_->nefc, m_->nv);
    int found = 0;
    for (int side = 0; side < 2; ++side)
      for (int r = 0; r < 2; ++r) {
        const int rod = r == 0 ? B::rod_a[side] : B::rod_b[side], foot = B::foot[side];
        const std::string name = std::string(side == 0 ? "l_" : "r_") + "loop_" + (r == 0 ? "a" : "b");
        const int e = mj_name2id(m_, mjOBJ_EQUALITY, name.c_str());
        const Vector3 tip(0, 0, -geo.ankle[side].rod_length[r]);
        const Vector3& att = geo.ankle[side].foot_attach[r];
        int row = -1;
        for (int k = 0; k < d_->nefc; ++k)
          if (d_->efc_type[k] == mjCNSTR_EQUALITY && d_->efc_id[k] == e) { row = k; break; }
        ASSERT_GE(row, 0) << name;
        ++found;
        const Vector3 res = data_.oMi[std::size_t(rod)].actPoint(tip) - data_.oMi[std::size_t(foot)].actPoint(att);
        w_pos.add(relError(res, Vector3(d_->efc_pos[row], d_->efc_pos[row + 1], d_->efc_pos[row + 2])));
        getPointJacobian(model_, data_, rod, tip, J1);
        getPointJacobian(model_, data_, foot, att, J2);
        w_J.add(relError(Mat<3, NV>(J1 - J2), MatX(efcJ.middleRows(row, 3) * Pq)));
      }
    EXPECT_EQ(found, 4);
  }
  EXPECT_LE(w_pos.value(), kTol);
  EXPECT_LE(w_J.value(), kTol);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// computeAllTerms: the one-pass fill of a tick (placements, joint Jacobians, velocities, bias
// accelerations, C + g, H) against MuJoCo at the same states.

TEST_F(MujocoBiped, AllTermsMatchAtRandomStates) {
  treeOnly();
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
    randomState(rng, q, v, a);
    const MatX Pq = P(q);
    const VecX pdv = Pdot_v(q, v);
    setState(q, v);
    mj_forward(m_, d_);
    const MatX Hmj = fullM();
    // v̇ = 0 in our coordinates is qacc = Ṗ v in MuJoCo's: the bias accelerations.
    Eigen::Map<VecX>(d_->qacc, m_->nv) = pdv;
    mj_rnePostConstraint(m_, d_);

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
