#pragma once
/// @file joint_kernels.hpp
/// The per-body kernels of the recursive algorithms, specialised on the joint type. For a body i
/// whose placement is λ(i)M_i = M_T M_J(q) (stored in Data::liMi) they compute
///   iX_λ m           (childActInvMotion: parent motion to the child)
///   λX*_i f          (childActForce: child force to the parent)
///   v += S q̇, a += v × S q̇ (+ S q̈)   (addJointMotion)
///   oX_i S           (worldMotionSubspace: the joint's World-frame Jacobian columns)
/// For an axis-typed revolute joint (JointRevoluteX/Y/Z) whose placement M_T has no rotation (the
/// common case, tested once per body and step: `plain`), M_J(q) is a rotation by (c, s) in the
/// plane (a, b) = (Axis+1, Axis+2) mod 3, so Rᵀ u = [u_Axis; c u_a + s u_b; c u_b - s u_a] (in
/// those slots) costs 4 products instead of 9, and S q̇ = q̇ e_Axis makes v × S q̇ two products per
/// 3-vector. Every other joint, or a rotated placement, uses the general SE3 actions (except in
/// worldMotionSubspace, which forms a ball joint's and a free flyer's columns directly).
#include "spwbc/model/joints.hpp"

namespace spwbc::detail {

/// Is R exactly the identity? (A joint placement without rotation.)
SPWBC_INLINE bool isIdentityRotation(const Matrix3& R) {
  return R(0, 0) == 1.0 && R(1, 1) == 1.0 && R(2, 2) == 1.0 && R(0, 1) == 0.0 && R(0, 2) == 0.0 &&
         R(1, 2) == 0.0 && R(1, 0) == 0.0 && R(2, 0) == 0.0 && R(2, 1) == 0.0;
}

/// iX_λ m = [Rᵀ w; Rᵀ (v - p × w)] for M = λ(i)M_i.
template <class J>
SPWBC_INLINE Motion childActInvMotion(const SE3& M, bool plain, const Motion& m) {
  if constexpr (AxisAlignedJoint<J>) {
    if (plain) {
      constexpr int k = J::axis_index, a = (k + 1) % 3, b = (k + 2) % 3;
      const Scalar c = M.R(a, a), s = M.R(b, a);
      const Vector3& p = M.p;
      const Scalar t[3] = {m[3] - (p[1] * m[2] - p[2] * m[1]), m[4] - (p[2] * m[0] - p[0] * m[2]),
                           m[5] - (p[0] * m[1] - p[1] * m[0])};
      Motion r;
      r[k] = m[k];
      r[a] = c * m[a] + s * m[b];
      r[b] = c * m[b] - s * m[a];
      r[3 + k] = t[k];
      r[3 + a] = c * t[a] + s * t[b];
      r[3 + b] = c * t[b] - s * t[a];
      return r;
    }
  }
  return M.actInvMotion(m);
}

/// λX*_i f = [R n + p × (R f); R f] for M = λ(i)M_i.
template <class J>
SPWBC_INLINE Force childActForce(const SE3& M, bool plain, const Force& f) {
  if constexpr (AxisAlignedJoint<J>) {
    if (plain) {
      constexpr int k = J::axis_index, a = (k + 1) % 3, b = (k + 2) % 3;
      const Scalar c = M.R(a, a), s = M.R(b, a);
      const Vector3& p = M.p;
      Scalar g[3], n[3];
      g[k] = f[3 + k];
      g[a] = c * f[3 + a] - s * f[3 + b];
      g[b] = s * f[3 + a] + c * f[3 + b];
      n[k] = f[k];
      n[a] = c * f[a] - s * f[b];
      n[b] = s * f[a] + c * f[b];
      Force r;
      r[0] = n[0] + (p[1] * g[2] - p[2] * g[1]);
      r[1] = n[1] + (p[2] * g[0] - p[0] * g[2]);
      r[2] = n[2] + (p[0] * g[1] - p[1] * g[0]);
      r[3] = g[0];
      r[4] = g[1];
      r[5] = g[2];
      return r;
    }
  }
  return M.actForce(f);
}

/// v += S q̇, then a += v × S q̇ with the updated v (Featherstone's v_i = iX_λ v_λ + S q̇,
/// a_i = iX_λ a_λ + S q̈ + v_i × S q̇, for Ṡ = 0; the S q̈ term is addJointAcceleration).
template <class J, class V>
SPWBC_INLINE void addJointMotion(const Vector3& axis, const Eigen::MatrixBase<V>& qd, Motion& v, Motion& acc) {
  if constexpr (AxisAlignedJoint<J>) {
    constexpr int k = J::axis_index, a = (k + 1) % 3, b = (k + 2) % 3;
    const Scalar w = qd[0];
    v[k] += w;
    // v × (w e_k) = [ω × e_k; v_lin × e_k] w, with (u × e_k)_a = u_b, (u × e_k)_b = -u_a.
    acc[a] += w * v[b];
    acc[b] -= w * v[a];
    acc[3 + a] += w * v[3 + b];
    acc[3 + b] -= w * v[3 + a];
  } else {
    const Motion vJ = J::motion(axis, qd);
    v += vJ;
    acc += crossMotion(v, vJ);
  }
}

/// a += S q̈.
template <class J, class A>
SPWBC_INLINE void addJointAcceleration(const Vector3& axis, const Eigen::MatrixBase<A>& qdd, Motion& acc) {
  if constexpr (AxisAlignedJoint<J>) acc[J::axis_index] += qdd[0];
  else acc += J::motion(axis, qdd);
}

/// cols = oX_i S (6×NV): the World-frame Jacobian columns of the joint of a body at oMi. With
/// oX_i = [R 0; [p]x R  R]: an axis-typed revolute joint gives [R e_k; p × R e_k], a ball joint
/// (S = [1; 0]) [R; [p]x R], a free flyer (S = 1, v = [ω; v]) oX_i itself: three cross products,
/// not the action of oX_i on S.
template <class J, class Out>
SPWBC_INLINE void worldMotionSubspace(const SE3& oMi, const Vector3& axis, const Eigen::MatrixBase<Out>& cols_) {
  auto& cols = const_cast<Eigen::MatrixBase<Out>&>(cols_);
  if constexpr (AxisAlignedJoint<J>) {
    const Vector3 w = oMi.R.col(J::axis_index);
    cols.template block<3, 1>(0, 0) = w;
    cols.template block<3, 1>(3, 0) = oMi.p.cross(w);
  } else if constexpr (J::kind == JointKind::Spherical || J::kind == JointKind::FreeFlyer) {
    cols.template block<3, 3>(0, 0) = oMi.R;  // the angular DoFs (a free flyer's first three)
    for (int j = 0; j < 3; ++j) cols.template block<3, 1>(3, j) = oMi.p.cross(oMi.R.col(j));
    if constexpr (J::kind == JointKind::FreeFlyer) {  // its linear DoFs: [0; R]
      cols.template block<3, 3>(0, 3).setZero();
      cols.template block<3, 3>(3, 3) = oMi.R;
    }
  } else if constexpr (J::NV > 0) {
    actMotionBlock(oMi, J::subspace(axis), cols);
  }
}

}  // namespace spwbc::detail
