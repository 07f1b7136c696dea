#pragma once
/// @file constraints.hpp
/// Loop-closure constraints at position, velocity and acceleration level (Sec. II-B).
///
/// For loop l with predecessor closure frame oMp = oMi[p] pMc and successor closure frame
/// oMs = oMi[s] sMc (world), and ω_b, ṗ_x the world angular velocity of body b and the world
/// velocity of the closure point x:
///
///   spherical (3 rows)  φ = p_s - p_p                         J_l v = ṗ_s - ṗ_p
///   revolute  (5 rows)  φ = [swing(R_pᵀR_s); p_s - p_p]      J_l v = [x_p y_p]ᵀ(ω_s - ω_p); ṗ_s - ṗ_p
///   weld      (6 rows)  φ = [log(R_s R_pᵀ); p_s - p_p]        J_l v = [ω_s - ω_p; ṗ_s - ṗ_p]
///
/// swing(R) = log SO(3) of the part of R that tilts the hinge axis z: for z' = R e_z it is
/// atan2(|e_z × z'|, z'_z) · (e_z × z')/|e_z × z'| restricted to x, y (the constraint-subspace rows
/// of eq. 2; zero iff R is a rotation about z). Position rows are world-aligned (eq. 2 writes them
/// in the predecessor frame; a rotation of the 3 rows spans the same subspace, and the world axes
/// make φ̇ = J_l v exact everywhere and match MuJoCo's <connect> rows). J_l is eq. 3, the T-rows of
/// the relative velocity Adj(pX)(sJ - pJ)v, with the rows rotated to the axes above.
///
/// Sign convention: γ := -J̇_l v, so that d/dt(J_l v) = 0  ⇔  J_l v̇ = γ   (eq. 6 with our rows;
/// the revolute term +x_pᵀ(ω_p × (ω_s - ω_p)) is eq. 5's T ᵀ(ᵖv × v_lk): the predecessor-fixed rows
/// turn with p). γ is the "Jacobian derivative term" (JDT) of Table V.
///
/// Call order: computeJointJacobians(model, data, q) → computeLoopJacobian (φ, J_l, J_la, J_lp);
///             computeBiasAccelerations(model, data, q, v) → computeLoopBias (γ).
///             forwardKinematics(model, data, q) → computeLoopResidual (φ only).
#include <cmath>

#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/loops/loop_set.hpp"
#include "spwbc/spatial/so3.hpp"

namespace spwbc {

namespace detail {

/// Swing part of a rotation about the hinge axis z, as the x/y components of its rotation vector.
inline Eigen::Matrix<Scalar, 2, 1> swingLog(const Matrix3& R) {
  const Vector3 z = R.col(2);
  const Eigen::Matrix<Scalar, 2, 1> s(-z.y(), z.x());  // (e_z × z)_{x,y}
  const Scalar sn = s.norm();
  const Scalar ang = std::atan2(sn, z.z());
  const Scalar k = sn < 1e-12 ? 1.0 : ang / sn;
  return k * s;
}

template <class LS, int l>
inline void closureFrames(const Data<typename LS::Tree>& data, const LoopModel<LS>& lm, LoopData<LS>& ld) {
  using C = typename LS::template ClosureAt<l>;
  ld.oMp[l] = data.oMi[C::pred] * lm.predPlacement[l];
  ld.oMs[l] = data.oMi[C::succ] * lm.succPlacement[l];
}

template <class LS, int l>
inline void closureResidual(LoopData<LS>& ld) {
  using C = typename LS::template ClosureAt<l>;
  constexpr int r0 = LS::row[l];
  const SE3& P = ld.oMp[l];
  const SE3& S = ld.oMs[l];
  if constexpr (C::kind == ClosureKind::Revolute)
    ld.phi.template segment<2>(r0) = swingLog(P.R.transpose() * S.R);
  else if constexpr (C::kind == ClosureKind::Weld)
    ld.phi.template segment<3>(r0) = log3(S.R * P.R.transpose());
  ld.phi.template segment<3>(r0 + C::NROT) = S.p - P.p;
}

}  // namespace detail

/// φ_l(q) (eqs. 1-2), rows of T only, into ld.phi; also ld.oMp / ld.oMs.
/// Needs the placements data.oMi (forwardKinematics or computeJointJacobians at q).
template <class LS>
void computeLoopResidual(const Model<typename LS::Tree>&, const Data<typename LS::Tree>& data,
                         const LoopModel<LS>& lm, LoopData<LS>& ld) {
  staticFor<LS::NL>([&](auto L) {
    detail::closureFrames<LS, L>(data, lm, ld);
    detail::closureResidual<LS, L>(ld);
  });
}

namespace detail {
template <class LS, bool Split = true>
void loopJacobianFromFrames(const Data<typename LS::Tree>& data, LoopData<LS>& ld);
}  // namespace detail

/// Loop Jacobian J_l (eq. 3, with the adjoint of eq. 4) into ld.J, its actuated / passive column
/// blocks J_la / J_lp (Sec. II-C) into ld.Ja / ld.Jp, and φ (eq. 2) into ld.phi.
/// Needs data.oMi and data.J: call computeJointJacobians(model, data, q) first.
/// Row frames: see the file comment (world-aligned, revolute rotation rows in the p closure frame).
template <class LS>
void computeLoopJacobian(const Model<typename LS::Tree>& model, const Data<typename LS::Tree>& data,
                         const LoopModel<LS>& lm, LoopData<LS>& ld) {
  computeLoopResidual(model, data, lm, ld);
  detail::loopJacobianFromFrames(data, ld);
}

namespace detail {
/// J_l (and, if Split, J_la / J_lp) from data.J and the closure frames already in ld
/// (computeLoopResidual). Unrolled over the loops and the columns: which side of a loop a DoF
/// moves is known at compile time (Tree::support), so there are no branches.
template <class LS, bool Split>
void loopJacobianFromFrames(const Data<typename LS::Tree>& data, LoopData<LS>& ld) {
  using Tree = typename LS::Tree;
  staticFor<LS::NL>([&](auto L) {
    constexpr int l = L;
    using C = typename LS::template ClosureAt<l>;
    constexpr int r0 = LS::row[l];
    constexpr int rl = r0 + C::NROT;  // first translational row
    const Vector3 pp = ld.oMp[l].p, ps = ld.oMs[l].p;
    const Vector3 dps = ps - pp;
    [[maybe_unused]] const Vector3 xp = ld.oMp[l].R.col(0), yp = ld.oMp[l].R.col(1);
    staticFor<Tree::NV>([&](auto K) {
      constexpr int k = K;
      if constexpr (!LS::cols[l][k]) {
        ld.J.template block<C::NC, 1>(r0, k).setZero();
      } else {
        constexpr bool onS = Tree::support[C::succ][k], onP = Tree::support[C::pred][k];
        const Vector3 w = data.J.template block<3, 1>(0, k);
        Vector3 dw, dv;  // column k of (ω_s - ω_p) and (ṗ_s - ṗ_p)
        if constexpr (onS && onP) {
          dw.setZero();
          dv = w.cross(dps);
        } else if constexpr (onS) {
          dw = w;
          dv = data.J.template block<3, 1>(3, k) + w.cross(ps);
        } else {
          dw = -w;
          dv = -(data.J.template block<3, 1>(3, k) + w.cross(pp));
        }
        if constexpr (C::kind == ClosureKind::Revolute) {
          ld.J(r0, k) = xp.dot(dw);
          ld.J(r0 + 1, k) = yp.dot(dw);
        } else if constexpr (C::kind == ClosureKind::Weld) {
          ld.J.template block<3, 1>(r0, k) = dw;
        }
        ld.J.template block<3, 1>(rl, k) = dv;
      }
    });
  });
  if constexpr (Split) {
    for (int i = 0; i < Tree::NV_ACTUATED; ++i) ld.Ja.col(i) = ld.J.col(Tree::actuated_v[std::size_t(i)]);
    for (int i = 0; i < Tree::NV_PASSIVE; ++i) ld.Jp.col(i) = ld.J.col(Tree::passive_v[std::size_t(i)]);
  }
}

}  // namespace detail

/// γ = -J̇_l v (eqs. 5-6, "JDT" of Table V) into ld.gamma, so that J_l v̇ = γ keeps the loops
/// closed at the acceleration level. Needs data.oMi, data.v, data.a from
/// computeBiasAccelerations(model, data, q, v). Consistent with the rows of computeLoopJacobian.
template <class LS>
void computeLoopBias(const Model<typename LS::Tree>&, const Data<typename LS::Tree>& data, const LoopModel<LS>& lm,
                     LoopData<LS>& ld) {
  staticFor<LS::NL>([&](auto L) {
    constexpr int l = L;
    using C = typename LS::template ClosureAt<l>;
    constexpr int r0 = LS::row[l];
    constexpr int rl = r0 + C::NROT;
    const SE3& oMb_p = data.oMi[C::pred];
    const SE3& oMb_s = data.oMi[C::succ];
    const Motion& vp = data.v[C::pred];
    const Motion& vs = data.v[C::succ];
    const Motion& ap = data.a[C::pred];
    const Motion& as = data.a[C::succ];
    // Classical bias acceleration of the closure point x (body coordinates), world axes:
    // R (a_lin + α × x + ω × (v_lin + ω × x)).
    auto pointBias = [](const SE3& oMb, const Motion& v, const Motion& a, const Vector3& x) -> Vector3 {
      const Vector3 w = v.head<3>();
      const Vector3 vx = v.tail<3>() + w.cross(x);
      return oMb.R * (a.tail<3>() + a.head<3>().cross(x) + w.cross(vx));
    };
    const Vector3 bp = pointBias(oMb_p, vp, ap, lm.predPlacement[l].p);
    const Vector3 bs = pointBias(oMb_s, vs, as, lm.succPlacement[l].p);
    ld.gamma.template segment<3>(rl) = bp - bs;
    if constexpr (C::kind != ClosureKind::Spherical) {
      const Vector3 wp = oMb_p.R * vp.head<3>(), ws = oMb_s.R * vs.head<3>();
      const Vector3 dalpha = oMb_s.R * as.head<3>() - oMb_p.R * ap.head<3>();
      if constexpr (C::kind == ClosureKind::Weld) {
        ld.gamma.template segment<3>(r0) = -dalpha;
      } else {
        const Matrix3 Rp = oMb_p.R * lm.predPlacement[l].R;
        const Vector3 turn = wp.cross(ws - wp);
        ld.gamma[r0] = -Rp.col(0).dot(dalpha) + Rp.col(0).dot(turn);
        ld.gamma[r0 + 1] = -Rp.col(1).dot(dalpha) + Rp.col(1).dot(turn);
      }
    }
  });
}

}  // namespace spwbc
