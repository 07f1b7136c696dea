#pragma once
// The reference biped with every revolute joint a run-time-axis JointRevolute (axis read from
// Model::axis): the same bodies, parents, actuation and mechanism tags as robots::BipedTree, whose
// revolute joints are axis-typed (JointRevoluteX/Y/Z); only the joint types differ.
// makeBipedRuntimeAxisModel() copies every parameter of robots::makeBipedModel(). Used by the
// dynamics tests (the general kernels against the axis-typed ones) and bench_dynamics (what the
// axis types save).
#include <type_traits>

#include "spwbc/robots/biped.hpp"

namespace spwbc::test {

/// A tree's Link with an axis-typed revolute joint replaced by the run-time-axis JointRevolute.
template <class L>
struct RuntimeAxisLink {
  using type = L;
};
template <int A, int P, Actuation Ac, Mechanism Me>
struct RuntimeAxisLink<Link<JointRevoluteAxis<A>, P, Ac, Me>> {
  using type = Link<JointRevolute, P, Ac, Me>;
};
template <class T>
struct RuntimeAxisTree;
template <class... Ls>
struct RuntimeAxisTree<Tree<Ls...>> {
  using type = Tree<typename RuntimeAxisLink<Ls>::type...>;
};

/// robots::BipedTree with every JointRevoluteX/Y/Z replaced by JointRevolute.
using BipedRuntimeAxisTree = RuntimeAxisTree<robots::BipedTree>::type;
static_assert(BipedRuntimeAxisTree::kinds == robots::BipedTree::kinds &&
              BipedRuntimeAxisTree::parents == robots::BipedTree::parents);
static_assert(std::is_same_v<BipedRuntimeAxisTree::JointAt<1>, JointRevolute> &&
              std::is_same_v<BipedRuntimeAxisTree::JointAt<8>, JointSpherical>);

/// Model<BipedRuntimeAxisTree> with every parameter of the reference biped.
inline Model<BipedRuntimeAxisTree> makeBipedRuntimeAxisModel() {
  const robots::BipedModel b = robots::makeBipedModel();
  Model<BipedRuntimeAxisTree> m;
  m.jointPlacement = b.jointPlacement;
  m.axis = b.axis;
  m.inertia = b.inertia;
  m.names = b.names;
  m.lowerPositionLimit = b.lowerPositionLimit;
  m.upperPositionLimit = b.upperPositionLimit;
  m.velocityLimit = b.velocityLimit;
  m.effortLimit = b.effortLimit;
  m.gravity = b.gravity;
  return m;
}

}  // namespace spwbc::test
