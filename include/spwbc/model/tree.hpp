#pragma once
/// @file tree.hpp
/// Compile-time description of a kinematic spanning tree (Featherstone's λ(i) parent array).
///
///   using MyTree = Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>,
///                       Link<JointRevolute, 0>,                      // actuated serial joint
///                       Link<JointSpherical, 1, Actuation::Passive, Mechanism::Parallel>>;
///
/// Bodies are numbered in the order listed (body i carries joint i and must come after its
/// parent). Every size (NB, NQ, NV, numbers of actuated, passive, serial and parallel DoFs) and every
/// index table is `static constexpr`, so algorithms unroll over the bodies and all matrices are
/// fixed-size.
#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <utility>

#include "spwbc/model/joints.hpp"

namespace spwbc {

/// Whether a joint is driven by a motor. The floating base is `Unactuated`.
enum class Actuation : std::uint8_t { Actuated, Passive, Unactuated };
/// Whether a joint belongs to the serial chain or to a parallel mechanism (Sec. II-A). RD-WBC fixes
/// the accelerations of every `Parallel` joint at zero (Sec. III-A).
enum class Mechanism : std::uint8_t { Serial, Parallel };

constexpr const char* to_string(Actuation a) {
  switch (a) {
    case Actuation::Actuated: return "actuated";
    case Actuation::Passive: return "passive";
    case Actuation::Unactuated: return "unactuated";
  }
  return "unknown";
}
constexpr const char* to_string(Mechanism m) { return m == Mechanism::Serial ? "serial" : "parallel"; }

/// One body of the tree and the joint that connects it to body `Parent` (-1: the world).
template <class J, int Parent, Actuation A = Actuation::Actuated, Mechanism M = Mechanism::Serial>
struct Link {
  static_assert(JointModel<J>, "a Link's joint type must model JointModel (model/joints.hpp)");
  static_assert(hasConstantSubspace<J>(), "joints with a configuration-dependent S are not supported yet");
  using Joint = J;
  static constexpr int parent = Parent;
  static constexpr Actuation actuation = A;
  static constexpr Mechanism mechanism = M;
};

namespace detail {
template <std::size_t N>
constexpr std::array<int, N> prefixSum(const std::array<int, N>& n) {
  std::array<int, N> r{};
  int s = 0;
  for (std::size_t i = 0; i < N; ++i) { r[i] = s; s += n[i]; }
  return r;
}
template <std::size_t N>
constexpr int sum(const std::array<int, N>& n) {
  int s = 0;
  for (int x : n) s += x;
  return s;
}
template <std::size_t N>
constexpr bool topologicallyOrdered(const std::array<int, N>& parents) {
  for (std::size_t i = 0; i < N; ++i)
    if (parents[i] >= int(i) || parents[i] < -1) return false;
  return true;
}
/// Categories of a body's joint, used to build the selection index tables.
enum class DofClass : std::uint8_t { Base, Actuated, Passive, Serial, Parallel, PassiveParallel, BaseOrSerial };
constexpr bool inClass(JointKind k, Actuation a, Mechanism m, DofClass c) {
  const bool base = k == JointKind::FreeFlyer;
  switch (c) {
    case DofClass::Base: return base;
    case DofClass::Actuated: return !base && a == Actuation::Actuated;
    case DofClass::Passive: return !base && a == Actuation::Passive;
    case DofClass::Serial: return !base && m == Mechanism::Serial;
    case DofClass::Parallel: return !base && m == Mechanism::Parallel;
    case DofClass::PassiveParallel: return !base && a == Actuation::Passive && m == Mechanism::Parallel;
    case DofClass::BaseOrSerial: return base || m == Mechanism::Serial;
  }
  return false;
}
template <std::size_t NB>
constexpr int countV(const std::array<int, NB>& nvs, const std::array<JointKind, NB>& k,
                     const std::array<Actuation, NB>& a, const std::array<Mechanism, NB>& m, DofClass c) {
  int n = 0;
  for (std::size_t i = 0; i < NB; ++i)
    if (inClass(k[i], a[i], m[i], c)) n += nvs[i];
  return n;
}
template <int N, std::size_t NB>
constexpr std::array<int, N> indicesV(const std::array<int, NB>& nvs, const std::array<int, NB>& idx,
                                      const std::array<JointKind, NB>& k, const std::array<Actuation, NB>& a,
                                      const std::array<Mechanism, NB>& m, DofClass c) {
  std::array<int, N> r{};
  int n = 0;
  for (std::size_t i = 0; i < NB; ++i)
    if (inClass(k[i], a[i], m[i], c))
      for (int j = 0; j < nvs[i]; ++j) r[std::size_t(n++)] = idx[i] + j;
  return r;
}
/// A list of types; UniqueTypes_t<Ts...> keeps the first occurrence of each.
template <class... Ts>
struct TypeList {};
template <class L, class... Ts>
struct UniqueTypes {
  using type = L;
};
template <class... Us, class T, class... Ts>
struct UniqueTypes<TypeList<Us...>, T, Ts...> {
  using type = typename UniqueTypes<std::conditional_t<(std::is_same_v<T, Us> || ...), TypeList<Us...>, TypeList<Us..., T>>,
                                    Ts...>::type;
};
template <class... Ts>
using UniqueTypes_t = typename UniqueTypes<TypeList<>, Ts...>::type;
/// Position of T in the list (-1 if absent).
template <class T, class... Us>
constexpr int typeIndex(TypeList<Us...>) {
  int i = 0, r = -1;
  ((std::is_same_v<T, Us> ? (r = i, ++i) : ++i), ...);
  return r;
}
}  // namespace detail

template <class... Links>
struct Tree {
  static constexpr int NB = int(sizeof...(Links));  ///< number of bodies (= joints)
  static_assert(NB > 0, "a tree needs at least one body");

  template <int i>
  using LinkAt = std::tuple_element_t<std::size_t(i), std::tuple<Links...>>;
  template <int i>
  using JointAt = typename LinkAt<i>::Joint;

  /// The tree's distinct joint types, and each body's position in that list (visitJoint).
  using JointTypes = detail::UniqueTypes_t<typename Links::Joint...>;
  static constexpr std::array<int, NB> joint_type{detail::typeIndex<typename Links::Joint>(JointTypes{})...};

  static constexpr std::array<int, NB> parents{Links::parent...};
  static constexpr std::array<int, NB> nqs{Links::Joint::NQ...};
  static constexpr std::array<int, NB> nvs{Links::Joint::NV...};
  static constexpr std::array<JointKind, NB> kinds{Links::Joint::kind...};
  static constexpr std::array<Actuation, NB> actuations{Links::actuation...};
  static constexpr std::array<Mechanism, NB> mechanisms{Links::mechanism...};
  static_assert(detail::topologicallyOrdered(parents), "each Link's parent must be -1 or a previously listed body");

  static constexpr std::array<int, NB> idx_q = detail::prefixSum(nqs);  ///< first q index of each joint
  static constexpr std::array<int, NB> idx_v = detail::prefixSum(nvs);  ///< first v index of each joint
  static constexpr int NQ = detail::sum(nqs);
  static constexpr int NV = detail::sum(nvs);

  /// Is body j on the path from the root to body i (j == i included)? (κ in Featherstone.)
  static constexpr bool supports(int j, int i) {
    while (i >= 0) {
      if (i == j) return true;
      i = parents[std::size_t(i)];
    }
    return false;
  }
  /// Body owning velocity index k.
  static constexpr int bodyOfV(int k) {
    for (int i = NB - 1; i >= 0; --i)
      if (nvs[std::size_t(i)] > 0 && k >= idx_v[std::size_t(i)]) return i;
    return -1;
  }
  /// Is velocity index k on the root-to-body-i path? (Jacobian sparsity.)
  static constexpr bool vSupports(int k, int i) { return supports(bodyOfV(k), i); }

 private:
  static constexpr std::array<std::array<bool, std::size_t(NV)>, std::size_t(NB)> makeSupportTable() {
    std::array<std::array<bool, std::size_t(NV)>, std::size_t(NB)> t{};
    for (int i = 0; i < NB; ++i)
      for (int k = 0; k < NV; ++k) t[std::size_t(i)][std::size_t(k)] = vSupports(k, i);
    return t;
  }

 public:
  /// support[i][k]: DoF k moves body i (the non-zero columns of body i's Jacobian).
  static constexpr std::array<std::array<bool, std::size_t(NV)>, std::size_t(NB)> support = makeSupportTable();

 private:
  static constexpr std::array<int, std::size_t(NV)> makeParentV() {
    std::array<int, std::size_t(NV)> t{};
    for (int k = 0; k < NV; ++k) {
      const int b = bodyOfV(k);
      if (k > idx_v[std::size_t(b)]) {
        t[std::size_t(k)] = k - 1;
        continue;
      }
      int a = parents[std::size_t(b)];
      while (a >= 0 && nvs[std::size_t(a)] == 0) a = parents[std::size_t(a)];
      t[std::size_t(k)] = a >= 0 ? idx_v[std::size_t(a)] + nvs[std::size_t(a)] - 1 : -1;
    }
    return t;
  }

 public:
  /// parent_v[k]: the DoF before k on the root-to-k support path (the previous DoF of the same
  /// joint, else the last DoF of the nearest ancestor with DoFs; -1 at the root), Pinocchio's
  /// parents_fromRow. Walking k, parent_v[k], ... visits every DoF that moves DoF k's body.
  static constexpr std::array<int, std::size_t(NV)> parent_v = makeParentV();

  static constexpr int NV_BASE = detail::countV(nvs, kinds, actuations, mechanisms, detail::DofClass::Base);
  static constexpr int NV_ACTUATED = detail::countV(nvs, kinds, actuations, mechanisms, detail::DofClass::Actuated);
  static constexpr int NV_PASSIVE = detail::countV(nvs, kinds, actuations, mechanisms, detail::DofClass::Passive);
  static constexpr int NV_SERIAL = detail::countV(nvs, kinds, actuations, mechanisms, detail::DofClass::Serial);
  static constexpr int NV_PARALLEL = detail::countV(nvs, kinds, actuations, mechanisms, detail::DofClass::Parallel);
  static constexpr int NV_PASSIVE_PARALLEL =
      detail::countV(nvs, kinds, actuations, mechanisms, detail::DofClass::PassiveParallel);
  static constexpr int NV_JOINTS = NV - NV_BASE;  ///< n_j: all non-base DoFs
  static_assert(NV_BASE == 0 || (kinds[0] == JointKind::FreeFlyer && NV_BASE == 6),
                "a free-flyer may only be the root body 0");
  static_assert(NV_ACTUATED + NV_PASSIVE + NV_BASE == NV,
                "every non-base joint is Actuated or Passive; the free-flyer is Unactuated");

  /// Velocity indices of each category, ascending (the selection matrices Π of the paper).
  static constexpr std::array<int, NV_BASE> base_v =
      detail::indicesV<NV_BASE>(nvs, idx_v, kinds, actuations, mechanisms, detail::DofClass::Base);
  static constexpr std::array<int, NV_ACTUATED> actuated_v =
      detail::indicesV<NV_ACTUATED>(nvs, idx_v, kinds, actuations, mechanisms, detail::DofClass::Actuated);
  static constexpr std::array<int, NV_PASSIVE> passive_v =
      detail::indicesV<NV_PASSIVE>(nvs, idx_v, kinds, actuations, mechanisms, detail::DofClass::Passive);
  static constexpr std::array<int, NV_SERIAL> serial_v =
      detail::indicesV<NV_SERIAL>(nvs, idx_v, kinds, actuations, mechanisms, detail::DofClass::Serial);
  static constexpr std::array<int, NV_PARALLEL> parallel_v =
      detail::indicesV<NV_PARALLEL>(nvs, idx_v, kinds, actuations, mechanisms, detail::DofClass::Parallel);
  /// Passive DoFs of the parallel mechanisms (rods, ball joints): no acceleration variable in RD-WBC.
  static constexpr std::array<int, NV_PASSIVE_PARALLEL> passive_parallel_v =
      detail::indicesV<NV_PASSIVE_PARALLEL>(nvs, idx_v, kinds, actuations, mechanisms, detail::DofClass::PassiveParallel);
  /// Floating base followed by the serial joints: the RD-WBC acceleration variables v̇_bs (Sec. IV-C).
  static constexpr std::array<int, NV_BASE + NV_SERIAL> base_serial_v =
      detail::indicesV<NV_BASE + NV_SERIAL>(nvs, idx_v, kinds, actuations, mechanisms, detail::DofClass::BaseOrSerial);
};

/// Calls f(std::type_identity<J>{}) with J the joint type of body i, chosen at run time among the
/// tree's distinct joint types (Tree::JointTypes): a run-time loop over the bodies then holds one
/// copy of f per joint type, not one per body.
template <class Tree, class F>
SPWBC_INLINE void visitJoint(int i, F&& f) {
  const int t = Tree::joint_type[std::size_t(i)];
  [&]<class... Js>(detail::TypeList<Js...>) {
    int k = 0;
    static_cast<void>(((t == k++ ? (f(std::type_identity<Js>{}), true) : false) || ...));
  }(typename Tree::JointTypes{});
}

/// Calls f(std::integral_constant<int, i>{}) for i = 0 .. N-1 (fully unrolled at compile time).
template <int N, class F>
inline void staticFor(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) {
    (f(std::integral_constant<int, I>{}), ...);
  }(std::make_integer_sequence<int, N>{});
}
/// Calls f for i = N-1 .. 0.
template <int N, class F>
inline void staticForReverse(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) {
    (f(std::integral_constant<int, N - 1 - I>{}), ...);
  }(std::make_integer_sequence<int, N>{});
}

}  // namespace spwbc
