#pragma once
/// @file loop_set.hpp
/// A set of closed-loop joints attached to a tree, with its sizes and index tables at compile time:
///
///   using Loops = LoopSet<MyTree, SphericalClosure<8, 6>, SphericalClosure<10, 6>>;
///   Loops::NC          total loop rows (m in the paper, Σ dim T_lk)
///   Loops::row[l]      first row of loop l in φ_l, J_l, γ
///   Loops::in_loop[k]  DoF k lies inside at least one loop (moves exactly one of its two sides)
///   Loops::forward_v   the unknowns of forward closed-loop kinematics: passive DoFs in loops
///   Loops::inverse_v   the unknowns of inverse kinematics (SPIK): parallel DoFs in loops
///
/// LoopModel holds the constant closure-frame placements; LoopData the results (φ, J_l, J_la,
/// J_lp, γ) and the closure frames of the last evaluation. Both are fixed-size.
#include <array>
#include <limits>
#include <tuple>

#include "spwbc/loops/closure.hpp"
#include "spwbc/model/data.hpp"

namespace spwbc {

template <class TreeT, class... Closures>
struct LoopSet {
  using Tree = TreeT;
  static constexpr int NL = int(sizeof...(Closures));   ///< number of loop joints
  static constexpr int NC = (0 + ... + Closures::NC);   ///< total constraint rows
  static constexpr int NV = Tree::NV;
  static constexpr int NQ = Tree::NQ;
  static_assert(((Closures::pred < Tree::NB && Closures::succ < Tree::NB) && ...),
                "closure bodies must be bodies of the tree");

  template <int l>
  using ClosureAt = std::tuple_element_t<std::size_t(l), std::tuple<Closures...>>;

  static constexpr std::array<int, NL> preds{Closures::pred...};
  static constexpr std::array<int, NL> succs{Closures::succ...};
  static constexpr std::array<int, NL> ncs{Closures::NC...};
  static constexpr std::array<ClosureKind, NL> kinds{Closures::kind...};
  static constexpr std::array<int, NL> row = detail::prefixSum(ncs);

 private:
  static constexpr std::array<bool, std::size_t(NV)> makeInLoop() {
    std::array<bool, std::size_t(NV)> r{};
    for (int l = 0; l < NL; ++l)
      for (int k = 0; k < NV; ++k)
        if (Tree::support[std::size_t(preds[std::size_t(l)])][std::size_t(k)] !=
            Tree::support[std::size_t(succs[std::size_t(l)])][std::size_t(k)])
          r[std::size_t(k)] = true;
    return r;
  }
  static constexpr bool isBaseV(int k) { return Tree::kinds[std::size_t(Tree::bodyOfV(k))] == JointKind::FreeFlyer; }
  static constexpr bool isPassiveV(int k) {
    return !isBaseV(k) && Tree::actuations[std::size_t(Tree::bodyOfV(k))] == Actuation::Passive;
  }
  static constexpr bool isParallelV(int k) {
    return !isBaseV(k) && Tree::mechanisms[std::size_t(Tree::bodyOfV(k))] == Mechanism::Parallel;
  }
  template <bool Forward>
  static constexpr int countUnknowns() {
    int n = 0;
    for (int k = 0; k < NV; ++k)
      if (in_loop[std::size_t(k)] && (Forward ? isPassiveV(k) : isParallelV(k))) ++n;
    return n;
  }
  template <int N, bool Forward>
  static constexpr std::array<int, N> unknowns() {
    std::array<int, N> r{};
    int n = 0;
    for (int k = 0; k < NV; ++k)
      if (in_loop[std::size_t(k)] && (Forward ? isPassiveV(k) : isParallelV(k))) r[std::size_t(n++)] = k;
    return r;
  }
  static constexpr std::array<std::array<bool, std::size_t(NV)>, std::size_t(NL)> makeCols() {
    std::array<std::array<bool, std::size_t(NV)>, std::size_t(NL)> r{};
    for (int l = 0; l < NL; ++l)
      for (int k = 0; k < NV; ++k)
        r[std::size_t(l)][std::size_t(k)] = Tree::support[std::size_t(preds[std::size_t(l)])][std::size_t(k)] ||
                                            Tree::support[std::size_t(succs[std::size_t(l)])][std::size_t(k)];
    return r;
  }

 public:
  /// in_loop[k]: DoF k moves one side of some loop but not the other (a joint "in" the loop).
  static constexpr std::array<bool, std::size_t(NV)> in_loop = makeInLoop();
  /// cols[l][k]: column k of loop l's rows of J_l can be non-zero (k moves p or s).
  static constexpr std::array<std::array<bool, std::size_t(NV)>, std::size_t(NL)> cols = makeCols();

  /// Forward kinematics unknowns (Sec. II-C): passive DoFs inside the loops.
  static constexpr int NV_FORWARD = countUnknowns<true>();
  static constexpr std::array<int, NV_FORWARD> forward_v = unknowns<NV_FORWARD, true>();
  /// Inverse kinematics (SPIK) unknowns: DoFs of the parallel mechanisms inside the loops
  /// (motors and rods); the serial DoFs (e.g. ankle pitch/roll) are the targets.
  static constexpr int NV_INVERSE = countUnknowns<false>();
  static constexpr std::array<int, NV_INVERSE> inverse_v = unknowns<NV_INVERSE, false>();
};

/// Constant parameters of a loop set: the closure frames on the predecessor and successor bodies.
template <class LS>
struct LoopModel {
  using Loops = LS;
  static constexpr int NL = LS::NL;
  static constexpr int NC = LS::NC;
  std::array<SE3, std::size_t(NL)> predPlacement{};  ///< closure frame in the predecessor body frame
  std::array<SE3, std::size_t(NL)> succPlacement{};  ///< closure frame in the successor body frame
  std::array<const char*, std::size_t(NL)> names{};  ///< loop names (static strings)
  /// Structural ranks of the unknown-column blocks of J_l, measured at the assembly configuration
  /// by initializeLoopModel (solvers.hpp). A rank below these during a solve is a singularity.
  /// Over-constrained loops (a planar four-bar closed by a 5-row revolute closure) have a structural
  /// rank below NC. -1: not measured, NC is assumed.
  int rank_forward = -1;
  int rank_inverse = -1;

  LoopModel() {
    for (auto& n : names) n = "";
  }
};

/// Results of the loop algorithms (constraints.hpp) for one LoopSet; one per thread.
template <class LS>
struct LoopData {
  using Loops = LS;
  using Tree = typename LS::Tree;
  static constexpr int NL = LS::NL, NC = LS::NC, NV = LS::NV;
  static constexpr int NA = Tree::NV_ACTUATED, NP = Tree::NV_PASSIVE;

  Vec<NC> phi = Vec<NC>::Zero();                 ///< φ_l(q), eqs. 1-2 (rows of T)
  Mat<NC, NV> J = Mat<NC, NV>::Zero();           ///< J_l, eq. 3: J_l v = T-rows of relative velocity
  Mat<NC, NA> Ja = Mat<NC, NA>::Zero();          ///< J_la: columns Tree::actuated_v of J_l
  Mat<NC, NP> Jp = Mat<NC, NP>::Zero();          ///< J_lp: columns Tree::passive_v of J_l
  Vec<NC> gamma = Vec<NC>::Zero();               ///< γ = -J̇_l v, so that J_l v̇ = γ (eqs. 5-6)
  std::array<SE3, std::size_t(NL)> oMp{};        ///< predecessor closure frames (world), last evaluation
  std::array<SE3, std::size_t(NL)> oMs{};        ///< successor closure frames (world), last evaluation

  LoopData() = default;
  explicit LoopData(const LoopModel<LS>&) {}
};

}  // namespace spwbc
