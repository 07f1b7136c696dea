#pragma once
/// @file kinematics.hpp
/// Forward kinematics (Featherstone ch. 3): body placements, and optionally body velocities and
/// accelerations, all recursively from the root.
///   λ(i)M_i = M_T,i M_J(q_i)                    (jointPlacement * joint transform)
///   v_i = iX_λ(i) v_λ(i) + S_i q̇_i
///   a_i = iX_λ(i) a_λ(i) + S_i q̈_i + v_i × S_i q̇_i     (body frame; Ṡ = 0 for our joints)
/// The per-body actions are the joint-specialised kernels of model/joint_kernels.hpp.
/// Results: data.liMi, data.oMi, data.v, data.a. Gravity is not included in data.a.
#include "spwbc/model/data.hpp"
#include "spwbc/model/joint_kernels.hpp"

namespace spwbc {

namespace detail {
/// λ(i)M_i = jointPlacement_i * M_J(q_i); with WithWorld also oM_i = oM_λ(i) λ(i)M_i, for body i
/// (a run-time index) whose joint type is J. RNEA and CRBA only need the local placements
/// (WithWorld = false).
template <class Tree, class J, bool WithWorld = true>
SPWBC_INLINE void fkPlacementOf(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, int i) {
  const std::size_t b = std::size_t(i);
  const int p = Tree::parents[b];
  const SE3& P = model.jointPlacement[b];
  SE3& M = data.liMi[b];
  if constexpr (J::kind == JointKind::Revolute || J::kind == JointKind::Spherical) {
    // M_J is a pure rotation: skip the translation product, and the rotation product when the
    // placement has none (the common case).
    M.p = P.p;
    const Matrix3& Rp = P.R;
    if (isIdentityRotation(Rp)) {
      J::rotation(model.axis[b], q.template segment<J::NQ>(Tree::idx_q[b]), M.R);
      if constexpr (WithWorld && AxisAlignedJoint<J>) {
        if (p >= 0) {
          // oR_i = oR_λ R_J(q) by columns: column Axis is oR_λ's, the other two are rotated by
          // (c, s) in their plane (12 products instead of 27).
          constexpr int k = J::axis_index, ka = (k + 1) % 3, kb = (k + 2) % 3;
          const Scalar c = M.R(ka, ka), sn = M.R(kb, ka);
          const SE3& oMp = data.oMi[std::size_t(p)];
          SE3& oM = data.oMi[b];
          oM.R.col(k) = oMp.R.col(k);
          oM.R.col(ka) = c * oMp.R.col(ka) + sn * oMp.R.col(kb);
          oM.R.col(kb) = c * oMp.R.col(kb) - sn * oMp.R.col(ka);
          oM.p.noalias() = oMp.R * P.p;
          oM.p += oMp.p;
          return;
        }
      }
    } else {
      Matrix3 RJ;
      J::rotation(model.axis[b], q.template segment<J::NQ>(Tree::idx_q[b]), RJ);
      M.R.noalias() = Rp * RJ;
    }
  } else if constexpr (J::NQ > 0) {
    M = P * J::transform(model.axis[b], q.template segment<J::NQ>(Tree::idx_q[b]));
  } else {
    M = P;
  }
  if constexpr (WithWorld) {
    if (p < 0)
      data.oMi[b] = M;
    else
      data.oMi[b] = data.oMi[std::size_t(p)] * M;
  }
}
/// The same for body i known at compile time.
template <class Tree, int i, bool WithWorld = true>
inline void fkPlacement(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  fkPlacementOf<Tree, typename Tree::template JointAt<i>, WithWorld>(model, data, q, i);
}
}  // namespace detail

/// Placements only: data.liMi, data.oMi.
template <class Tree>
void forwardKinematics(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  staticFor<Tree::NB>([&](auto I) { detail::fkPlacement<Tree, I>(model, data, q); });
}

/// Placements and body velocities (data.v, body frame).
template <class Tree>
void forwardKinematics(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v) {
  staticFor<Tree::NB>([&](auto I) {
    constexpr int i = I;
    using J = typename Tree::template JointAt<i>;
    constexpr int p = Tree::parents[i];
    detail::fkPlacement<Tree, i>(model, data, q);
    Motion vi = Motion::Zero();
    if constexpr (p >= 0)
      vi = detail::childActInvMotion<J>(data.liMi[i], detail::isIdentityRotation(model.jointPlacement[i].R), data.v[p]);
    if constexpr (J::NV > 0) vi += J::motion(model.axis[i], v.template segment<J::NV>(Tree::idx_v[i]));
    data.v[i] = vi;
  });
}

namespace detail {
/// Velocity and acceleration of body i from its parent's (needs data.liMi[i]); WithAcceleration =
/// false is the step at v̇ = 0 (the bias acceleration):
///   v_i = iX_λ v_λ + S_i q̇_i,   a_i = iX_λ a_λ + v_i × S_i q̇_i (+ S_i q̈_i).
template <bool WithAcceleration, class Tree, class J>
SPWBC_INLINE void velocityAccelerationStepOf(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NV>& v,
                                             const Vec<Tree::NV>* a, int i) {
  const std::size_t b = std::size_t(i);
  const int p = Tree::parents[b];
  Motion vi = Motion::Zero(), ai = Motion::Zero();
  if (p >= 0) {
    const bool plain = isIdentityRotation(model.jointPlacement[b].R);
    vi = childActInvMotion<J>(data.liMi[b], plain, data.v[std::size_t(p)]);
    ai = childActInvMotion<J>(data.liMi[b], plain, data.a[std::size_t(p)]);
  }
  if constexpr (J::NV > 0) {
    addJointMotion<J>(model.axis[b], v.template segment<J::NV>(Tree::idx_v[b]), vi, ai);
    if constexpr (WithAcceleration) addJointAcceleration<J>(model.axis[b], a->template segment<J::NV>(Tree::idx_v[b]), ai);
  }
  data.v[b] = vi;
  data.a[b] = ai;
}

/// Forward pass of placements, velocities and accelerations; WithAcceleration = false is the pass at
/// v̇ = 0 (the bias accelerations).
template <bool WithAcceleration, class Tree>
void fkVelocityAcceleration(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q,
                            const Vec<Tree::NV>& v, const Vec<Tree::NV>* a) {
  for (int i = 0; i < Tree::NB; ++i)  // a run-time loop: one step per joint type (visitJoint)
    visitJoint<Tree>(i, [&](auto J) {
      using JT = typename decltype(J)::type;
      fkPlacementOf<Tree, JT>(model, data, q, i);
      velocityAccelerationStepOf<WithAcceleration, Tree, JT>(model, data, v, a, i);
    });
}
}  // namespace detail

/// Placements, body velocities and body accelerations (data.a, body frame, without gravity).
template <class Tree>
void forwardKinematics(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v,
                       const Vec<Tree::NV>& a) {
  detail::fkVelocityAcceleration<true>(model, data, q, v, &a);
}

/// Body velocities and the accelerations at v̇ = 0 (the bias accelerations from which J̇v is read,
/// see algorithms/bias_acceleration.hpp).
template <class Tree>
void computeBiasAccelerations(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q,
                              const Vec<Tree::NV>& v) {
  detail::fkVelocityAcceleration<false>(model, data, q, v, nullptr);
}

/// Placement of a frame rigidly attached to body `body` at `placement` (body frame), in the world.
template <class Tree>
SE3 framePlacement(const Data<Tree>& data, int body, const SE3& placement = SE3()) {
  return data.oMi[std::size_t(body)] * placement;
}

}  // namespace spwbc
