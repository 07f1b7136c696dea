#pragma once
/// @file mechanism.hpp
/// Type-level helpers to assemble trees and loop sets from mechanism templates: a mechanism
/// exposes `Links` (a std::tuple of Link<...>) and `Closures` (a std::tuple of closures); these
/// are appended to a tree / loop set at compile time, so all sizes stay static. A template's
/// `addToModel` / `addToLoopModel` check that its links are where it says (`linksPlacedAt`) and that
/// the loop set holds its closures (`containsClosures`): a template appended at the wrong body index
/// is a compile error with a sentence, not a wrong tree.
///
///   using T  = AppendLinks_t<Tree<Link<JointFixed, -1, Actuation::Unactuated>>, Ankle2RSS1U<0, 1>::Links>;
///   using LS = MakeLoopSet_t<T, Ankle2RSS1U<0, 1>::Closures>;
#include <tuple>
#include <type_traits>
#include <utility>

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

namespace detail {
template <class TreeT, int First, class LinkTuple, std::size_t... I>
constexpr bool linksPlacedAt(std::index_sequence<I...>) {
  if constexpr (First < 0 || First + int(sizeof...(I)) > TreeT::NB) {
    return false;
  } else {
    return (std::is_same_v<typename TreeT::template LinkAt<First + int(I)>, std::tuple_element_t<I, LinkTuple>> && ...);
  }
}
template <class LS, class C, int... L>
constexpr bool hasClosure(std::integer_sequence<int, L...>) {
  return (std::is_same_v<typename LS::template ClosureAt<L>, C> || ...);
}
template <class LS, class... C>
constexpr bool containsClosures(std::tuple<C...>*) {
  return (hasClosure<LS, C>(std::make_integer_sequence<int, LS::NL>{}) && ...);
}
}  // namespace detail

/// Are the links of LinkTuple (a mechanism's `Links`) the bodies First, First + 1, ... of TreeT, in
/// order? False when they were appended where the tree had another number of bodies than First
/// (their parent indices are relative to First, so the types then differ) or lie outside it.
template <class TreeT, int First, class LinkTuple>
constexpr bool linksPlacedAt() {
  return detail::linksPlacedAt<TreeT, First, LinkTuple>(std::make_index_sequence<std::tuple_size_v<LinkTuple>>{});
}
/// Does the loop set LS contain every closure of ClosureTuple (a mechanism's `Closures`)?
template <class LS, class ClosureTuple>
constexpr bool containsClosures() {
  return detail::containsClosures<LS>(static_cast<ClosureTuple*>(nullptr));
}

}  // namespace spwbc
