#pragma once
/// @file mechanism.hpp
/// Type-level helpers to assemble trees and loop sets from mechanism templates: a mechanism
/// exposes `Links` (a std::tuple of Link<...>) and `Closures` (a std::tuple of closures); these
/// are appended to a tree / loop set at compile time, so all sizes stay static.
///
///   using T  = AppendLinks_t<Tree<Link<JointFixed, -1, Actuation::Unactuated>>, Ankle2RSS1U<0, 1>::Links>;
///   using LS = MakeLoopSet_t<T, Ankle2RSS1U<0, 1>::Closures>;
#include <tuple>

#include "spwbc/loops/loop_set.hpp"

namespace spwbc {

template <class TreeT, class LinkTuple>
struct AppendLinks;
template <class... A, class... B>
struct AppendLinks<Tree<A...>, std::tuple<B...>> {
  using type = Tree<A..., B...>;
};
/// Tree<A..., B...> from Tree<A...> and std::tuple<B...>.
template <class TreeT, class LinkTuple>
using AppendLinks_t = typename AppendLinks<TreeT, LinkTuple>::type;

template <class TreeT, class... ClosureTuples>
struct MakeLoopSet;
template <class TreeT, class... C>
struct MakeLoopSet<TreeT, std::tuple<C...>> {
  using type = LoopSet<TreeT, C...>;
};
template <class TreeT, class... C1, class... C2, class... Rest>
struct MakeLoopSet<TreeT, std::tuple<C1...>, std::tuple<C2...>, Rest...> {
  using type = typename MakeLoopSet<TreeT, std::tuple<C1..., C2...>, Rest...>::type;
};
/// LoopSet<TreeT, all closures of the given std::tuple<closures...> in order>.
template <class TreeT, class... ClosureTuples>
using MakeLoopSet_t = typename MakeLoopSet<TreeT, ClosureTuples...>::type;

}  // namespace spwbc
