#pragma once
/// @file crba.hpp
/// Composite-rigid-body algorithm (Featherstone Table 6.2): the joint-space inertia matrix H(q) of
/// eq. 9, full and symmetric, in data.M.
///   I^c_i = I_i + Σ_children λX*_c I^c_c cX_λ;   F = I^c_i S_i;   H_ii = S_iᵀ F;
///   then walking j up the ancestors: F = λ(j)X*_j F, H_λ(j) i = S_λ(j)ᵀ F (and its transpose).
/// The ancestor walk is unrolled at compile time, so every block has a fixed size.
#include "spwbc/algorithms/kinematics.hpp"

namespace spwbc {

namespace detail {
template <class Tree, int i, int j, int NVI>
inline void crbaAncestors(const Model<Tree>& model, Data<Tree>& data, Mat<6, NVI>& F) {
  constexpr int p = Tree::parents[j];
  if constexpr (p >= 0) {
    actForceBlock(data.liMi[j], F, F);
    using JP = typename Tree::template JointAt<p>;
    if constexpr (JP::NV > 0) {
      const auto blk = JP::projectForce(model.axis[p], F);
      data.M.template block<JP::NV, NVI>(Tree::idx_v[p], Tree::idx_v[i]) = blk;
      data.M.template block<NVI, JP::NV>(Tree::idx_v[i], Tree::idx_v[p]) = blk.transpose();
    }
    crbaAncestors<Tree, i, p, NVI>(model, data, F);
  }
}
}  // namespace detail

/// H(q) in data.M (full symmetric; entries of DoFs on different branches are zero).
template <class Tree>
const Mat<Tree::NV, Tree::NV>& crba(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  forwardKinematics(model, data, q);
  for (int i = 0; i < Tree::NB; ++i) data.Ycrb[std::size_t(i)] = model.inertia[std::size_t(i)];
  data.M.setZero();
  staticForReverse<Tree::NB>([&](auto I) {
    constexpr int i = I;
    using J = typename Tree::template JointAt<i>;
    constexpr int p = Tree::parents[i];
    if constexpr (J::NV > 0) {
      const Mat<6, J::NV> S = J::subspace(model.axis[i]);
      Mat<6, J::NV> F = Mat<6, J::NV>::Zero();
      data.Ycrb[i].mulBlock(S, F);
      data.M.template block<J::NV, J::NV>(Tree::idx_v[i], Tree::idx_v[i]) = J::projectForce(model.axis[i], F);
      detail::crbaAncestors<Tree, i, i, J::NV>(model, data, F);
    }
    if constexpr (p >= 0) data.Ycrb[p] += data.Ycrb[i].transformed(data.liMi[i]);
  });
  return data.M;
}

}  // namespace spwbc
