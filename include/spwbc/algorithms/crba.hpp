#pragma once
/// @file crba.hpp
/// Composite-rigid-body algorithm (Featherstone Table 6.2) for the joint-space inertia matrix H(q)
/// of eq. 9, full and symmetric, in data.M. World-frame variant (as Pinocchio's default): with the
/// motion subspaces J_i = oX_i S_i and the inertias I^c_i expressed in the world frame, composite
/// inertias are plain sums and every block is a product of small fixed-size matrices:
///   I^c_i = oI_i + Σ_children I^c_c;   F_i = I^c_i J_i;   H_ji = J_jᵀ F_i  for j ∈ ancestors(i) ∪ {i}.
/// The forward pass is the placement pass unrolled over the bodies at compile time, then two run-time
/// loops over the bodies (the Jacobian columns, one copy per joint type; the World-frame inertias
/// oI_i); the backward pass is one run-time loop over compile-time tables (crbaBackwardPass). Side
/// results: data.oMi, data.liMi, data.J (the World-frame joint Jacobians, as computeJointJacobians)
/// and data.Ycrb (world frame).
/// Entries of DoFs on different branches are structural zeros: they are zero from Data's
/// construction and never written.
#include "spwbc/algorithms/jacobian.hpp"

namespace spwbc {

namespace detail {
/// Forward step of the CRBA: oI_i, every body's inertia in the World frame (needs data.oMi), into
/// data.Ycrb. One run-time loop with the transform inlined once (as one out-of-line call per body
/// from the unrolled placement pass the CRBA measured 1.30 vs 1.27 µs: docs/benchmarks.md).
template <class Tree>
SPWBC_INLINE void crbaWorldInertias(const Model<Tree>& model, Data<Tree>& data) {
  for (int i = 0; i < Tree::NB; ++i)
    model.inertia[std::size_t(i)].transformedToInline(data.oMi[std::size_t(i)], data.Ycrb[std::size_t(i)]);
}
/// A free-flyer root whose six DoFs move every body (a floating-base robot): the walk stops at them
/// and their six rows of column c are one fixed-size product J_rootᵀ F_c (no per-DoF indexing).
template <class Tree>
constexpr bool freeFlyerRootBlock() {
  if (Tree::kinds[0] != JointKind::FreeFlyer) return false;
  for (int b = 0; b < Tree::NB; ++b)
    if (!Tree::supports(0, b)) return false;
  return true;
}
/// Backward pass of the CRBA (needs data.J and data.Ycrb = oI complete), one run-time loop over the
/// bodies from the leaves to the root and over each body's DoFs c (compile-time tables, no
/// per-body code, so the pass is a few hundred bytes of code whatever the tree):
///   F_c = I^c_i J_c;   H_kc = H_ck = J_kᵀ F_c  for k = c, parent_v[c], ... (every DoF moving i;
///   a free-flyer root's six DoFs by one 6 × 6 product, freeFlyerRootBlock);
///   I^c_λ(i) += I^c_i.
/// H_kc and H_ck are one product, so H == Hᵀ exactly (also inside a multi-DoF joint's block).
template <class Tree>
inline void crbaBackwardPass(Data<Tree>& data) {
  constexpr bool root_block = freeFlyerRootBlock<Tree>();
  constexpr int k_stop = root_block ? 6 : 0;  // the walk's last DoF
  for (int i = Tree::NB - 1; i >= 0; --i) {
    const std::size_t b = std::size_t(i);
    const Inertia& Yc = data.Ycrb[b];
    const int v0 = Tree::idx_v[b], v1 = v0 + Tree::nvs[b];
    for (int c = v0; c < v1; ++c) {
      const Force F = Yc * Motion(data.J.col(c));
      int k = c;
      for (; k >= k_stop; k = Tree::parent_v[std::size_t(k)]) {
        const Scalar h = data.J.col(k).dot(F);
        data.M(k, c) = h;
        data.M(c, k) = h;
      }
      if constexpr (root_block) {  // k = 5, or c itself for the root's own columns
        // H_kc = J_kᵀ F_c for the six root DoFs; inside the root's block (c < 6) the later column
        // overwrites both triangles, so H stays exactly symmetric there too
        const Vector6 h = data.J.template leftCols<6>().transpose() * F;
        data.M.template block<6, 1>(0, c) = h;
        data.M.template block<1, 6>(c, 0) = h.transpose();
      }
    }
    const int p = Tree::parents[b];
    if (p >= 0) data.Ycrb[std::size_t(p)] += Yc;
  }
}
}  // namespace detail

/// H(q) in data.M (full symmetric).
template <class Tree>
const Mat<Tree::NV, Tree::NV>& crba(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  staticFor<Tree::NB>([&](auto I) { detail::fkPlacement<Tree, I>(model, data, q); });
  detail::jointJacobiansFromPlacements(model, data);
  detail::crbaWorldInertias(model, data);
  detail::crbaBackwardPass(data);
  return data.M;
}

}  // namespace spwbc
