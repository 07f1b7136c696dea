#pragma once
/// @file mujoco_state.hpp
/// The one map between spwbc's state (q, v) and MuJoCo's (qpos, qvel) for any spwbc Tree: either
/// its MJCF names every body and joint after the spwbc Model (tools/mjcf_writer.hpp does; init),
/// or the header was generated from the MJCF (spwbc_codegen's MujocoIndex; initFromIndex). Used
/// by the MuJoCo backend and every MuJoCo cross-check test, generated models' included. Addresses
/// are read from the loaded mjModel (jnt_qposadr, jnt_dofadr), never assumed.
///
/// Conventions (docs/conventions.md):
///   spwbc q:  free-flyer [p; x y z w], ball [x y z w], hinge angle.  MuJoCo qpos: [p; w x y z], [w x y z].
///   spwbc v:  free-flyer [ω_b; v_b] (body frame, v_b = Rᵀ ṗ), ball ω (child frame), hinge rate.
///   MuJoCo qvel: free joint [ṗ (world); ω_b (body)], ball ω (child frame), hinge rate.
/// so v_mj = P(q) v with P = identity except the free-joint block qvel[0:3] = R v_b,
/// qvel[3:6] = ω_b, and v̇_mj = P v̇ + Ṗ v with Ṗ v = R (ω_b × v_b) in the free joint's linear slots.
/// Dynamics then map as H = Pᵀ H_mj P, τ = Pᵀ τ_mj, C + g = Pᵀ (qfrc_bias + H_mj Ṗ v), and
/// Jacobians as J = J_mj P (tests/mujoco derives these).
///
/// Example / test infrastructure (needs MuJoCo), not part of include/.
#include <mujoco/mujoco.h>

#include <spwbc/model/model.hpp>

#include <array>
#include <string>

namespace spwbc::sim {

template <class TreeT>
class MujocoStateMap {
 public:
  using Tree = TreeT;
  static constexpr int NB = Tree::NB, NQ = Tree::NQ, NV = Tree::NV;

  /// Looks up every spwbc body and its joint (same name) in `m`. Returns false, with `error` set,
  /// if a body or joint is missing or nq / nv differ from the tree's.
  bool init(const mjModel* m, const Model<Tree>& model, std::string* error = nullptr) {
    auto fail = [&](const std::string& msg) {
      if (error) *error = msg;
      return false;
    };
    if (m->nq != NQ || m->nv != NV) return fail("the MJCF's nq / nv are not the spwbc tree's");
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      body_[b] = mj_name2id(m, mjOBJ_BODY, model.names[b]);
      joint_[b] = mj_name2id(m, mjOBJ_JOINT, model.names[b]);
      if (body_[b] < 1 || joint_[b] < 0 || m->jnt_bodyid[joint_[b]] != body_[b])
        return fail(std::string("no MuJoCo body with a joint named ") + model.names[b]);
      qadr_[b] = m->jnt_qposadr[joint_[b]];
      dadr_[b] = m->jnt_dofadr[joint_[b]];
    }
    return true;
  }

  /// From the index maps of a header generated from the same MJCF (`MujocoIndex`: body[i], joint[i]
  /// of spwbc body i, -1 for a fixed joint). Returns false, with `error` set, if the loaded model is
  /// not the one the header was generated from (nq, nv, body count, a joint on another body).
  template <class Index>
  bool initFromIndex(const mjModel* m, std::string* error = nullptr) {
    auto fail = [&](const std::string& msg) {
      if (error) *error = msg;
      return false;
    };
    if (m->nq != NQ || m->nv != NV || Index::nq != NQ || Index::nv != NV || m->nbody != Index::nbody)
      return fail("the MJCF is not the one the header was generated from (nq / nv / nbody)");
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      body_[b] = Index::body[b];
      joint_[b] = Index::joint[b];
      const bool fixed = Tree::kinds[b] == JointKind::Fixed;
      if (body_[b] < 1 || body_[b] >= m->nbody || (fixed != (joint_[b] < 0)) ||
          (!fixed && (joint_[b] >= m->njnt || m->jnt_bodyid[joint_[b]] != body_[b])))
        return fail(std::string("the generated index of body ") + std::to_string(i) + " does not match the MJCF");
      qadr_[b] = fixed ? -1 : m->jnt_qposadr[joint_[b]];
      dadr_[b] = fixed ? -1 : m->jnt_dofadr[joint_[b]];
    }
    return true;
  }

  int body(int i) const { return body_[std::size_t(i)]; }      ///< MuJoCo body id of spwbc body i
  int joint(int i) const { return joint_[std::size_t(i)]; }    ///< MuJoCo joint id
  int qposAdr(int i) const { return qadr_[std::size_t(i)]; }   ///< first qpos of body i's joint
  int dofAdr(int i) const { return dadr_[std::size_t(i)]; }    ///< first qvel of body i's joint

  /// (q, v) → (qpos, qvel).
  void toMujoco(const Vec<NQ>& q, const Vec<NV>& v, mjtNum* qpos, mjtNum* qvel) const {
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int iq = Tree::idx_q[b], iv = Tree::idx_v[b], a = qadr_[b], dv = dadr_[b];
      switch (Tree::kinds[b]) {
        case JointKind::Revolute:
          qpos[a] = q[iq];
          qvel[dv] = v[iv];
          break;
        case JointKind::Spherical:
          qpos[a] = q[iq + 3];
          for (int k = 0; k < 3; ++k) qpos[a + 1 + k] = q[iq + k];
          for (int k = 0; k < 3; ++k) qvel[dv + k] = v[iv + k];
          break;
        case JointKind::FreeFlyer: {
          for (int k = 0; k < 3; ++k) qpos[a + k] = q[iq + k];
          qpos[a + 3] = q[iq + 6];
          for (int k = 0; k < 3; ++k) qpos[a + 4 + k] = q[iq + 3 + k];
          const Vector3 pdot = baseRotation(q, iq) * v.template segment<3>(iv + 3);
          for (int k = 0; k < 3; ++k) qvel[dv + k] = pdot[k];
          for (int k = 0; k < 3; ++k) qvel[dv + 3 + k] = v[iv + k];
          break;
        }
        case JointKind::Fixed: break;
      }
    }
  }
  void toMujoco(const Vec<NQ>& q, const Vec<NV>& v, mjData* d) const { toMujoco(q, v, d->qpos, d->qvel); }

  /// (qpos, qvel) → (q, v).
  void fromMujoco(const mjtNum* qpos, const mjtNum* qvel, Vec<NQ>& q, Vec<NV>& v) const {
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int iq = Tree::idx_q[b], iv = Tree::idx_v[b], a = qadr_[b], dv = dadr_[b];
      switch (Tree::kinds[b]) {
        case JointKind::Revolute:
          q[iq] = qpos[a];
          v[iv] = qvel[dv];
          break;
        case JointKind::Spherical:
          for (int k = 0; k < 3; ++k) q[iq + k] = qpos[a + 1 + k];
          q[iq + 3] = qpos[a];
          for (int k = 0; k < 3; ++k) v[iv + k] = qvel[dv + k];
          break;
        case JointKind::FreeFlyer: {
          for (int k = 0; k < 3; ++k) q[iq + k] = qpos[a + k];
          for (int k = 0; k < 3; ++k) q[iq + 3 + k] = qpos[a + 4 + k];
          q[iq + 6] = qpos[a + 3];
          const Vector3 pdot(qvel[dv], qvel[dv + 1], qvel[dv + 2]);
          for (int k = 0; k < 3; ++k) v[iv + k] = qvel[dv + 3 + k];
          v.template segment<3>(iv + 3) = baseRotation(q, iq).transpose() * pdot;
          break;
        }
        case JointKind::Fixed: break;
      }
    }
  }
  void fromMujoco(const mjData* d, Vec<NQ>& q, Vec<NV>& v) const { fromMujoco(d->qpos, d->qvel, q, v); }

  /// P(q): v_mj = P v (rows in MuJoCo's dof order, columns in spwbc's).
  Mat<NV, NV> velocityMap(const Vec<NQ>& q) const {
    Mat<NV, NV> P = Mat<NV, NV>::Zero();
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int iv = Tree::idx_v[b], dv = dadr_[b];
      switch (Tree::kinds[b]) {
        case JointKind::Revolute: P(dv, iv) = 1; break;
        case JointKind::Spherical: P.template block<3, 3>(dv, iv).setIdentity(); break;
        case JointKind::FreeFlyer:
          P.template block<3, 3>(dv, iv + 3) = baseRotation(q, Tree::idx_q[b]);
          P.template block<3, 3>(dv + 3, iv).setIdentity();
          break;
        case JointKind::Fixed: break;
      }
    }
    return P;
  }
  /// Ṗ v (MuJoCo dof order): R (ω_b × v_b) in the free joint's linear slots, zero elsewhere.
  Vec<NV> velocityMapDotTimes(const Vec<NQ>& q, const Vec<NV>& v) const {
    Vec<NV> r = Vec<NV>::Zero();
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      if (Tree::kinds[b] != JointKind::FreeFlyer) continue;
      const int iv = Tree::idx_v[b];
      r.template segment<3>(dadr_[b]) =
          baseRotation(q, Tree::idx_q[b]) * v.template segment<3>(iv).cross(v.template segment<3>(iv + 3));
    }
    return r;
  }

 private:
  static Matrix3 baseRotation(const Vec<NQ>& q, int iq) {
    return Quaternion(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]).normalized().toRotationMatrix();
  }
  std::array<int, std::size_t(NB)> body_{}, joint_{}, qadr_{}, dadr_{};
};

}  // namespace spwbc::sim
