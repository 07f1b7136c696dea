#pragma once
/// @file model.hpp
/// Model: the constant parameters of a tree (Pinocchio-style Model/Data split). Sizes come from the
/// Tree type; the values (placements, axes, inertias, limits, names) are filled once at start-up.
#include <cstring>

#include "spwbc/model/tree.hpp"

namespace spwbc {

template <class TreeT>
struct Model {
  using Tree = TreeT;
  static constexpr int NB = Tree::NB;
  static constexpr int NQ = Tree::NQ;
  static constexpr int NV = Tree::NV;
  using ConfigVector = Vec<NQ>;
  using TangentVector = Vec<NV>;

  /// Placement of joint i's frame in its parent body's frame (λ(i)M_J0); the body frame of i is
  /// the joint frame moved by the joint: λ(i)M_i(q) = jointPlacement[i] * M_J(q_i).
  std::array<SE3, NB> jointPlacement{};
  /// Joint axis in the joint frame (unit vector; used by revolute joints only).
  std::array<Vector3, NB> axis{};
  /// Spatial inertia of each body about its body-frame origin, in body axes.
  std::array<Inertia, NB> inertia{};
  /// Body names (also the joint names), e.g. "l_knee". Static strings, never owned.
  std::array<const char*, NB> names{};

  ConfigVector lowerPositionLimit = ConfigVector::Constant(-1e10);
  ConfigVector upperPositionLimit = ConfigVector::Constant(1e10);
  TangentVector velocityLimit = TangentVector::Constant(1e10);
  /// Motor torque limit per DoF (0 for passive joints, which have no motor).
  TangentVector effortLimit = TangentVector::Zero();
  Vector3 gravity = Vector3(0.0, 0.0, -9.81);

  Model() {
    for (auto& a : axis) a = Vector3::UnitZ();
    staticFor<NB>([&](auto I) {  // axis-typed revolute joints: their axis
      if constexpr (AxisAlignedJoint<typename Tree::template JointAt<I>>)
        axis[std::size_t(I)] = Tree::template JointAt<I>::unitAxis();
    });
    for (auto& n : names) n = "";
  }

  /// Joint i's placement in its parent, its axis (revolute joints) and body i's inertia.
  void setJoint(int i, const SE3& placement, const Vector3& joint_axis, const Inertia& body_inertia) {
    jointPlacement[std::size_t(i)] = placement;
    axis[std::size_t(i)] = joint_axis;
    inertia[std::size_t(i)] = body_inertia;
  }
  /// Limits of body i's one-DoF joint: position [lo, hi] (at its q index), velocity and effort
  /// (at its v index; effort 0 for a passive joint).
  void setJointLimits(int i, Scalar lo, Scalar hi, Scalar velocity, Scalar effort) {
    const int iq = Tree::idx_q[std::size_t(i)], iv = Tree::idx_v[std::size_t(i)];
    lowerPositionLimit[iq] = lo;
    upperPositionLimit[iq] = hi;
    velocityLimit[iv] = velocity;
    effortLimit[iv] = effort;
  }

  /// Body index of `name`, or -1 if there is none.
  int bodyId(const char* name) const {
    for (int i = 0; i < NB; ++i)
      if (std::strcmp(names[std::size_t(i)], name) == 0) return i;
    return -1;
  }
  /// Whether every axis-typed revolute joint (JointRevoluteX/Y/Z) has Model::axis equal to its
  /// type's axis (the MJCF writer and other readers of Model::axis rely on it).
  bool axesMatchJointTypes() const {
    bool ok = true;
    staticFor<NB>([&](auto I) {
      if constexpr (AxisAlignedJoint<typename Tree::template JointAt<I>>)
        ok = ok && axis[std::size_t(I)] == Tree::template JointAt<I>::unitAxis();
    });
    return ok;
  }
  /// Sum of all body masses.
  Scalar totalMass() const {
    Scalar m = 0;
    for (const auto& Y : inertia) m += Y.m;
    return m;
  }
};

}  // namespace spwbc
