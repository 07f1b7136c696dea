#pragma once
/// @file jacobian.hpp
/// Joint and frame Jacobians, 6×NV, rows [angular; linear].
///   computeJointJacobians: data.J, the motion subspace of every DoF in the World frame
///     (column k = oX_i S_i,k: spatial velocity at the world origin produced by v_k = 1).
///   getFrameJacobian: the Jacobian of a frame rigidly attached to a body, expressed in
///     ReferenceFrame::Local ([omega; v] of the frame origin, frame axes),
///     ReferenceFrame::World (spatial velocity at the world origin, world axes) or
///     ReferenceFrame::LocalWorldAligned ([omega; d/dt p] of the frame origin, world axes).
///   Columns of DoFs that do not move the body are zero.
#include "spwbc/algorithms/kinematics.hpp"

namespace spwbc {

namespace detail {
/// Columns of data.J for joint i: its motion subspace in the World frame, oX_i S_i (needs data.oMi[i]).
template <class Tree, class J>
SPWBC_INLINE void jointJacobianColumnsOf(const Model<Tree>& model, Data<Tree>& data, int i) {
  const std::size_t b = std::size_t(i);
  if constexpr (J::NV > 0)
    worldMotionSubspace<J>(data.oMi[b], model.axis[b], data.J.template middleCols<J::NV>(Tree::idx_v[b]));
}
/// data.J from the placements already in data.oMi (computeJointJacobians without the FK pass): one
/// run-time loop, one copy of the step per joint type (measured faster than the columns unrolled
/// into the placement pass: docs/benchmarks.md).
template <class Tree>
inline void jointJacobiansFromPlacements(const Model<Tree>& model, Data<Tree>& data) {
  for (int i = 0; i < Tree::NB; ++i)
    visitJoint<Tree>(i, [&](auto J) { jointJacobianColumnsOf<Tree, typename decltype(J)::type>(model, data, i); });
}
}  // namespace detail

/// data.J (World frame) at configuration q; also runs forwardKinematics(q).
template <class Tree>
void computeJointJacobians(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  forwardKinematics(model, data, q);
  detail::jointJacobiansFromPlacements(model, data);
}

/// Jacobian of the frame oMf = data.oMi[body] * placement, from data.J (call
/// computeJointJacobians first). J is overwritten (6×NV).
template <class Tree, class Out>
void getFrameJacobian(const Model<Tree>&, const Data<Tree>& data, int body, const SE3& placement,
                      ReferenceFrame frame, const Eigen::MatrixBase<Out>& J_) {
  auto& J = const_cast<Eigen::MatrixBase<Out>&>(J_);
  const auto& sup = Tree::support[std::size_t(body)];
  const SE3 oMf = data.oMi[std::size_t(body)] * placement;
  for (int k = 0; k < Tree::NV; ++k) {
    if (!sup[std::size_t(k)]) {
      J.col(k).setZero();
      continue;
    }
    const Vector3 w = data.J.template block<3, 1>(0, k);
    const Vector3 v0 = data.J.template block<3, 1>(3, k);
    switch (frame) {
      case ReferenceFrame::World:
        J.col(k) = data.J.col(k);
        break;
      case ReferenceFrame::LocalWorldAligned:
        J.template block<3, 1>(0, k) = w;
        J.template block<3, 1>(3, k) = v0 + w.cross(oMf.p);
        break;
      case ReferenceFrame::Local:
        J.template block<3, 1>(0, k).noalias() = oMf.R.transpose() * w;
        J.template block<3, 1>(3, k).noalias() = oMf.R.transpose() * (v0 + w.cross(oMf.p));
        break;
    }
  }
}

/// Jacobian of body `body`'s own frame (placement identity).
template <class Tree, class Out>
void getBodyJacobian(const Model<Tree>& model, const Data<Tree>& data, int body, ReferenceFrame frame,
                     const Eigen::MatrixBase<Out>& J) {
  getFrameJacobian(model, data, body, SE3(), frame, J);
}

/// 3×NV translational Jacobian of a point fixed on body `body` (point in body coordinates), world
/// axes: d/dt p_world = Jp v. Call computeJointJacobians first.
template <class Tree, class Out>
void getPointJacobian(const Model<Tree>&, const Data<Tree>& data, int body, const Vector3& point,
                      const Eigen::MatrixBase<Out>& Jp_) {
  auto& Jp = const_cast<Eigen::MatrixBase<Out>&>(Jp_);
  const auto& sup = Tree::support[std::size_t(body)];
  const Vector3 p = data.oMi[std::size_t(body)].actPoint(point);
  for (int k = 0; k < Tree::NV; ++k) {
    if (!sup[std::size_t(k)]) {
      Jp.col(k).setZero();
      continue;
    }
    Jp.col(k) = data.J.template block<3, 1>(3, k) + data.J.template block<3, 1>(0, k).cross(p);
  }
}

}  // namespace spwbc
