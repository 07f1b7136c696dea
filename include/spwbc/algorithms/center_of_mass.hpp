#pragma once
/// @file center_of_mass.hpp
/// Centre of mass, its Jacobian and the total mass.
///   com = Σ m_i c_i / Σ m_i (world);   d com/dt = Jcom v,
///   Jcom[:, k] = m_sub(i) / m · (J_lin,k + J_ang,k × c_sub(i)) for DoF k of joint i, where
///   m_sub, c_sub are the mass and CoM of the subtree that joint i moves.
#include "spwbc/algorithms/jacobian.hpp"

namespace spwbc {

/// Subtree masses and CoMs (data.mass, data.com, world frame) from placements in data.oMi
/// (call forwardKinematics first). Returns the whole-robot CoM, data.com[0] for a single-root tree.
template <class Tree>
Vector3 centerOfMass(const Model<Tree>& model, Data<Tree>& data) {
  for (int i = 0; i < Tree::NB; ++i) {
    const auto b = std::size_t(i);
    data.mass[b] = model.inertia[b].m;
    data.com[b] = model.inertia[b].m * data.oMi[b].actPoint(model.inertia[b].com());  // m c, for now
  }
  for (int i = Tree::NB - 1; i > 0; --i) {
    const int p = Tree::parents[std::size_t(i)];
    if (p >= 0) {
      data.mass[std::size_t(p)] += data.mass[std::size_t(i)];
      data.com[std::size_t(p)] += data.com[std::size_t(i)];
    }
  }
  Vector3 c = Vector3::Zero();
  Scalar m = 0;
  for (int i = 0; i < Tree::NB; ++i) {
    const auto b = std::size_t(i);
    if (Tree::parents[b] < 0) {
      c += data.com[b];
      m += data.mass[b];
    }
    if (data.mass[b] > 0) data.com[b] /= data.mass[b];
  }
  return m > 0 ? Vector3(c / m) : Vector3::Zero();
}

/// forwardKinematics(q), then centerOfMass.
template <class Tree>
Vector3 centerOfMass(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  forwardKinematics(model, data, q);
  return centerOfMass(model, data);
}

/// Jcom (3×NV, world) from the joint Jacobians data.J and the subtree masses / CoMs data.mass,
/// data.com (computeJointJacobians or computeAllTerms, then centerOfMass): the file comment's
/// Jcom[:, k] = m_sub(i) / m · (J_lin,k + J_ang,k × c_sub(i)).
template <class Tree, class Out>
void centerOfMassJacobianFromSubtrees(const Model<Tree>& model, const Data<Tree>& data, Out&& Jcom) {
  const Scalar m = model.totalMass();
  for (int k = 0; k < Tree::NV; ++k) {
    const auto i = std::size_t(Tree::bodyOfV(k));
    const Vector3 w = data.J.template block<3, 1>(0, k);
    Jcom.col(k) = (data.mass[i] / m) * (data.J.template block<3, 1>(3, k) + w.cross(data.com[i]));
  }
}

/// data.Jcom (3×NV, world) at q; also computes data.J, data.mass, data.com. Returns the CoM.
template <class Tree>
Vector3 jacobianCenterOfMass(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q) {
  computeJointJacobians(model, data, q);
  const Vector3 c = centerOfMass(model, data);
  centerOfMassJacobianFromSubtrees(model, data, data.Jcom);
  return c;
}

/// Total mass of the model.
template <class Tree>
Scalar totalMass(const Model<Tree>& model) {
  return model.totalMass();
}

}  // namespace spwbc
