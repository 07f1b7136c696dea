#pragma once
/// @file data.hpp
/// Data: every intermediate result of the algorithms for one Model, sized at compile time.
/// One Data per thread; create it once (it is a few tens of kilobytes: keep it static or a member,
/// not a stack temporary inside a 1 kHz loop).
#include "spwbc/model/model.hpp"

namespace spwbc {

template <class TreeT>
struct Data {
  using Tree = TreeT;
  static constexpr int NB = Tree::NB;
  static constexpr int NQ = Tree::NQ;
  static constexpr int NV = Tree::NV;

  // --- forward kinematics (algorithms/kinematics.hpp)
  std::array<SE3, NB> liMi{};  ///< body i in its parent's frame
  std::array<SE3, NB> oMi{};   ///< body i in the world frame
  std::array<Motion, NB> v{};  ///< body spatial velocity, body frame
  std::array<Motion, NB> a{};  ///< body spatial acceleration (d/dt of v, body frame; no gravity)

  // --- Jacobians (algorithms/jacobian.hpp)
  Mat<6, NV> J = Mat<6, NV>::Zero();  ///< joint motion subspaces in the World frame, column per DoF

  // --- dynamics (algorithms/rnea.hpp, crba.hpp)
  std::array<Motion, NB> a_gf{};      ///< body acceleration including -gravity (RNEA)
  std::array<Force, NB> f{};          ///< body-to-body force transmitted by joint i, body frame
  std::array<Inertia, NB> Ycrb{};     ///< composite rigid-body inertias, World frame (crba)
  Vec<NV> tau = Vec<NV>::Zero();      ///< RNEA result H v̇ + C + g
  Vec<NV> nle = Vec<NV>::Zero();      ///< C(q,v) + g(q)
  Vec<NV> g = Vec<NV>::Zero();        ///< g(q)
  Mat<NV, NV> M = Mat<NV, NV>::Zero();  ///< joint-space inertia matrix H(q), full symmetric

  // --- centre of mass (algorithms/center_of_mass.hpp)
  std::array<Scalar, NB> mass{};      ///< subtree masses
  std::array<Vector3, NB> com{};      ///< subtree centres of mass, world frame
  Mat<3, NV> Jcom = Mat<3, NV>::Zero();  ///< d com / d v (world)

  Data() = default;
  explicit Data(const Model<TreeT>&) {}
};

}  // namespace spwbc
