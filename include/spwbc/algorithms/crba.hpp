#pragma once
/// @file crba.hpp
/// Composite-rigid-body algorithm (Featherstone Table 6.2) for the joint-space inertia matrix H(q)
/// of eq. 9, full and symmetric, in data.M. World-frame variant (as Pinocchio's default): with the
/// motion subspaces J_i = oX_i S_i and the inertias I^c_i expressed in the world frame, composite
/// inertias are plain sums and every block is a product of small fixed-size matrices:
///   I^c_i = oI_i + Σ_children I^c_c;   F_i = I^c_i J_i;   H_ji = J_jᵀ F_i  for j ∈ ancestors(i) ∪ {i}.
/// The bodies are unrolled at compile time; each body's ancestor DoFs are a compile-time list. Side results: data.oMi, data.liMi, data.J (the
/// World-frame joint Jacobians, as computeJointJacobians) and data.Ycrb (world frame).
/// Entries of DoFs on different branches are structural zeros: they are zero from Data's
/// construction and never written.
#include "spwbc/algorithms/jacobian.hpp"

namespace spwbc {

namespace detail {
/// The velocity indices of the proper ancestors of body i (the DoFs k < idx_v[i] that move it).
template <class Tree, int i>
constexpr auto ancestorDofs() {
  constexpr int n = [] {
    int c = 0;
    for (int k = 0; k < Tree::idx_v[i]; ++k) c += Tree::support[i][std::size_t(k)] ? 1 : 0;
    return c;
  }();
  std::array<int, std::size_t(n)> r{};
  std::size_t c = 0;
  for (int k = 0; k < Tree::idx_v[i]; ++k)
    if (Tree::support[i][std::size_t(k)]) r[c++] = k;
  return r;
}
/// H_ki = J_kᵀ F_i (and H_ik) for every ancestor DoF k of body i: a loop over a compile-time index
/// list rather than an unrolled walk, so the code grows with the number of bodies, not with the
/// sum of their depths.
template <class Tree, int i, int NVI>
inline void crbaAncestors(Data<Tree>& data, const Mat<6, NVI>& F) {
  static constexpr auto dofs = ancestorDofs<Tree, i>();
  for (const int k : dofs) {
    const Mat<1, NVI> row = data.J.col(k).transpose() * F;
    data.M.template block<1, NVI>(k, Tree::idx_v[i]) = row;
    data.M.template block<NVI, 1>(Tree::idx_v[i], k) = row.transpose();
  }
}
}  // namespace detail

namespace detail {
/// Forward step of the CRBA for body i: oI_i, the inertia in the World frame (needs data.oMi[i]).
template <class Tree, int i>
SPWBC_INLINE void crbaWorldInertia(const Model<Tree>& model, Data<Tree>& data) {
  data.Ycrb[i] = model.inertia[i].transformed(data.oMi[i]);
}
/// Backward step of the CRBA for body i: F_i = I^c_i J_i, the H blocks of i and its ancestors, and
/// I^c_λ(i) += I^c_i (needs data.J and data.Ycrb[i] complete).
template <class Tree, int i>
inline void crbaBackwardStep(Data<Tree>& data) {
  using J = typename Tree::template JointAt<i>;
  constexpr int p = Tree::parents[i];
  if constexpr (J::NV > 0) {
    const auto Ji = data.J.template middleCols<J::NV>(Tree::idx_v[i]);
    const Mat<6, J::NV> F = data.Ycrb[i].mulBlock(Ji);
    if constexpr (J::NV == 1) {
      data.M(Tree::idx_v[i], Tree::idx_v[i]) = Ji.col(0).dot(F.col(0));
    } else {  // symmetrise the diagonal block so that H == Hᵀ exactly
      const Mat<J::NV, J::NV> Hii = Ji.transpose() * F;
      data.M.template block<J::NV, J::NV>(Tree::idx_v[i], Tree::idx_v[i]) = 0.5 * (Hii + Hii.transpose());
    }
    crbaAncestors<Tree, i, J::NV>(data, F);
  }
  if constexpr (p >= 0) data.Ycrb[p] += data.Ycrb[i];
}
}  // namespace detail

/// H(q) in data.M (full symmetric).
template <class Tree>
const Mat<Tree::NV, Tree::NV>& crba(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  staticFor<Tree::NB>([&](auto I) {
    constexpr int i = I;
    detail::fkPlacement<Tree, i>(model, data, q);
    detail::jointJacobianColumns<Tree, i>(model, data);
    detail::crbaWorldInertia<Tree, i>(model, data);
  });
  staticForReverse<Tree::NB>([&](auto I) { detail::crbaBackwardStep<Tree, I>(data); });
  return data.M;
}

}  // namespace spwbc
