#pragma once
/// @file serial_model.hpp
/// The serial model that DMC (Fig. 3) controls, derived from a full series-parallel description:
///   * the tree without its Mechanism::Parallel bodies (cranks, rods, couplers): SerialTree_t;
///     each kept body keeps its joint, placement, axis and limits; a serial joint that a loop
///     drives (ankle pitch / roll behind a 2RSS-1U, a knee behind a parallelogram) becomes an
///     actuated joint of the serial model;
///   * the parallel bodies' inertias lumped into their nearest kept ancestor at an assembly
///     configuration (makeSerialModel);
///   * the mechanism Jacobian M of the loops (MechanismMap): with S the serial DoFs inside the
///     loops and P the parallel ones, J_l,S v_S + J_l,P v_P = 0 (eq. 3) gives the minimum-norm
///     v_P = −J_l,P⁺ J_l,S v_S; M is its rows at the actuated DoFs, θ̇ = M v_S. By virtual power
///     with massless mechanisms τ_S = Mᵀ τ_motor, so DMC maps its serial torques by
///     τ_motor = M⁻ᵀ τ_S (least squares when M is not square). The serial model's torque limits of
///     the driven joints are the box the motor limits allow at the assembly configuration,
///     |τ_S,k| ≤ Σ_i |M_ik| τ̄_i, larger than the true polytope: why DMC can ask a motor for more
///     than it has (Sec. V-B2, Fig. 7).
#include <array>

#include <Eigen/QR>

#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/loops/constraints.hpp"
#include "spwbc/loops/solvers.hpp"
#include "spwbc/wbc/description.hpp"

namespace spwbc::wbc {

namespace detail {
template <class Tree>
constexpr bool keptInSerial(int i) {
  return Tree::kinds[std::size_t(i)] == JointKind::FreeFlyer || Tree::mechanisms[std::size_t(i)] == Mechanism::Serial;
}
template <class Tree>
constexpr int serialBodyCount() {
  int n = 0;
  for (int i = 0; i < Tree::NB; ++i) n += keptInSerial<Tree>(i) ? 1 : 0;
  return n;
}
/// Full body -> serial body (-1: a parallel body, removed).
template <class Tree>
constexpr std::array<int, std::size_t(Tree::NB)> serialBodyMap() {
  std::array<int, std::size_t(Tree::NB)> m{};
  int n = 0;
  for (int i = 0; i < Tree::NB; ++i) m[std::size_t(i)] = keptInSerial<Tree>(i) ? n++ : -1;
  return m;
}
template <class Tree>
constexpr std::array<int, std::size_t(serialBodyCount<Tree>())> serialToFull() {
  std::array<int, std::size_t(serialBodyCount<Tree>())> m{};
  int n = 0;
  for (int i = 0; i < Tree::NB; ++i)
    if (keptInSerial<Tree>(i)) m[std::size_t(n++)] = i;
  return m;
}
/// Is every kept body's parent kept (no serial body hangs below a parallel one)?
template <class Tree>
constexpr bool serialParentsKept() {
  for (int i = 0; i < Tree::NB; ++i)
    if (keptInSerial<Tree>(i) && Tree::parents[std::size_t(i)] >= 0 && !keptInSerial<Tree>(Tree::parents[std::size_t(i)]))
      return false;
  return true;
}
/// Is some DoF of body i inside a loop?
template <class Loops>
constexpr bool bodyInLoop(int i) {
  using Tree = typename Loops::Tree;
  for (int j = 0; j < Tree::nvs[std::size_t(i)]; ++j)
    if (Loops::in_loop[std::size_t(Tree::idx_v[std::size_t(i)] + j)]) return true;
  return false;
}
template <class Loops, int i>
constexpr Actuation serialActuation() {
  using Tree = typename Loops::Tree;
  constexpr Actuation a = Tree::actuations[std::size_t(i)];
  if constexpr (a == Actuation::Passive) return bodyInLoop<Loops>(i) ? Actuation::Actuated : Actuation::Passive;
  return a;
}
template <class Loops, class Seq>
struct SerialTreeImpl;
template <class Loops, std::size_t... I>
struct SerialTreeImpl<Loops, std::index_sequence<I...>> {
  using Full = typename Loops::Tree;
  static constexpr auto s2f = serialToFull<Full>();
  static constexpr auto f2s = serialBodyMap<Full>();
  static constexpr int parentOf(int full_body) {
    const int p = Full::parents[std::size_t(full_body)];
    return p < 0 ? -1 : f2s[std::size_t(p)];
  }
  using type = Tree<Link<typename Full::template JointAt<s2f[I]>, parentOf(s2f[I]), serialActuation<Loops, s2f[I]>(),
                         Mechanism::Serial>...>;
};
}  // namespace detail

/// The serial tree of a loop set's tree (parallel bodies removed, loop-driven joints actuated).
template <class Loops>
struct SerialTree {
  using Full = typename Loops::Tree;
  static_assert(detail::serialParentsKept<Full>(),
                "the serial model needs every serial body's parent to be serial (a serial body below a parallel "
                "body is not supported)");
  using type = typename detail::SerialTreeImpl<Loops, std::make_index_sequence<std::size_t(detail::serialBodyCount<Full>())>>::type;
  static constexpr auto full_to_serial = detail::serialBodyMap<Full>();  ///< -1: removed
  static constexpr auto serial_to_full = detail::serialToFull<Full>();
};
template <class Loops>
using SerialTree_t = typename SerialTree<Loops>::type;

/// The derived description DMC solves on: the serial tree, no loops, the same frames (their
/// bodies mapped), contacts and modes.
template <RobotDescription D>
struct SerialDescription {
  using Full = D;
  using Tree = SerialTree_t<typename D::Loops>;
  using Loops = LoopSet<Tree>;
  using Frames = typename D::Frames;  // frame ids unchanged; bodies through SerialTree::full_to_serial
  using Contacts = typename D::Contacts;
  using Modes = typename D::Modes;
};

/// The mechanism Jacobian θ̇_motor = M v_S of a loop set (see the file comment) and the torque map.
template <class LS>
struct MechanismMap {
  using Tree = typename LS::Tree;
 private:
  static constexpr bool isBase(int k) { return Tree::kinds[std::size_t(Tree::bodyOfV(k))] == JointKind::FreeFlyer; }
  static constexpr bool isSerialInLoop(int k) {
    return LS::in_loop[std::size_t(k)] && !isBase(k) && Tree::mechanisms[std::size_t(Tree::bodyOfV(k))] == Mechanism::Serial;
  }
  static constexpr bool isActuated(int k) {
    return !isBase(k) && Tree::actuations[std::size_t(Tree::bodyOfV(k))] == Actuation::Actuated;
  }
  static constexpr int countS() {
    int n = 0;
    for (int k = 0; k < Tree::NV; ++k) n += isSerialInLoop(k) ? 1 : 0;
    return n;
  }
  static constexpr int countAP() {
    int n = 0;
    for (int k : LS::inverse_v) n += isActuated(k) ? 1 : 0;
    return n;
  }

 public:
  static constexpr int NS = countS();          ///< serial DoFs inside the loops (driven joints)
  static constexpr int NP = LS::NV_INVERSE;    ///< parallel DoFs inside the loops
  static constexpr int NAP = countAP();        ///< actuated parallel DoFs (motors)
  static constexpr int NC = LS::NC;
  static constexpr std::array<int, NS> serial_v = [] {
    std::array<int, NS> r{};
    int n = 0;
    for (int k = 0; k < Tree::NV; ++k)
      if (isSerialInLoop(k)) r[std::size_t(n++)] = k;
    return r;
  }();
  static constexpr std::array<int, NAP> motor_v = [] {
    std::array<int, NAP> r{};
    int n = 0;
    for (int k : LS::inverse_v)
      if (isActuated(k)) r[std::size_t(n++)] = k;
    return r;
  }();
  static constexpr std::array<int, NAP> motor_in_p = [] {
    std::array<int, NAP> r{};
    int n = 0;
    for (int j = 0; j < NP; ++j)
      if (isActuated(LS::inverse_v[std::size_t(j)])) r[std::size_t(n++)] = j;
    return r;
  }();

  Mat<NAP, NS> M = Mat<NAP, NS>::Zero();  ///< θ̇_motor = M v_S
  int rank = 0;                           ///< numerical rank of J_l,P in the last compute()

  /// M from the loop Jacobian ld.J (computeLoopJacobian at a closed q). False if J_l,P lost rank
  /// below the loop model's structural rank (a singular mechanism).
  bool compute(const LoopModel<LS>& lm, const LoopData<LS>& ld, Scalar rank_tol = 1e-10) {
    Mat<NC, NP> JP;
    Mat<NC, NS> JS;
    for (int j = 0; j < NP; ++j) JP.col(j) = ld.J.col(LS::inverse_v[std::size_t(j)]);
    for (int j = 0; j < NS; ++j) JS.col(j) = ld.J.col(serial_v[std::size_t(j)]);
    const Mat<NC, NC> G = JP * JP.transpose();
    spwbc::detail::PivotedCholesky<NC> chol;
    chol.compute(G, rank_tol);
    rank = chol.rank;
    const int need = lm.rank_inverse >= 0 ? lm.rank_inverse : NC;
    if (rank < need) return false;
    for (int s = 0; s < NS; ++s) {
      const Vec<NC> y = chol.solve(-JS.col(s));
      const Vec<NP> x = JP.transpose() * y;
      for (int a = 0; a < NAP; ++a) M(a, s) = x[motor_in_p[std::size_t(a)]];
    }
    return M.allFinite();
  }

  /// τ_motor with Mᵀ τ_motor = τ_S (eq. of virtual power); false if Mᵀ has not full rank.
  bool motorTorques(const Vec<NS>& tau_s, Vec<NAP>& tau_m) const {
    const Mat<NS, NAP> Mt = M.transpose();
    Eigen::ColPivHouseholderQR<Mat<NS, NAP>> qr(Mt);
    if (qr.rank() < std::min(NS, NAP)) return false;
    tau_m = qr.solve(tau_s);
    return tau_m.allFinite();
  }
};

/// The serial model of a description: kept bodies' parameters, parallel inertias lumped into the
/// nearest kept ancestor at the closed configuration q_assembly, loop-driven joints given the
/// motor-limit box as effort limit. Returns false if the mechanism map is singular at q_assembly.
template <RobotDescription D>
bool makeSerialModel(const Model<typename D::Tree>& full, const LoopModel<typename D::Loops>& lm,
                     Data<typename D::Tree>& data, LoopData<typename D::Loops>& ld,
                     const Vec<D::Tree::NQ>& q_assembly, Model<SerialTree_t<typename D::Loops>>& m) {
  using Full = typename D::Tree;
  using ST = SerialTree<typename D::Loops>;
  using S = typename ST::type;
  for (int i = 0; i < S::NB; ++i) {
    const auto s = std::size_t(i);
    const auto b = std::size_t(ST::serial_to_full[s]);
    m.jointPlacement[s] = full.jointPlacement[b];
    m.axis[s] = full.axis[b];
    m.inertia[s] = full.inertia[b];
    m.names[s] = full.names[b];
    for (int j = 0; j < S::nqs[s]; ++j) {
      m.lowerPositionLimit[S::idx_q[s] + j] = full.lowerPositionLimit[Full::idx_q[b] + j];
      m.upperPositionLimit[S::idx_q[s] + j] = full.upperPositionLimit[Full::idx_q[b] + j];
    }
    for (int j = 0; j < S::nvs[s]; ++j) {
      m.velocityLimit[S::idx_v[s] + j] = full.velocityLimit[Full::idx_v[b] + j];
      m.effortLimit[S::idx_v[s] + j] = full.effortLimit[Full::idx_v[b] + j];
    }
  }
  m.gravity = full.gravity;
  forwardKinematics(full, data, q_assembly);
  for (int i = 0; i < Full::NB; ++i) {
    if (ST::full_to_serial[std::size_t(i)] >= 0) continue;
    int a = Full::parents[std::size_t(i)];
    while (ST::full_to_serial[std::size_t(a)] < 0) a = Full::parents[std::size_t(a)];
    const SE3 aMi = data.oMi[std::size_t(a)].actInv(data.oMi[std::size_t(i)]);
    m.inertia[std::size_t(ST::full_to_serial[std::size_t(a)])] += full.inertia[std::size_t(i)].transformed(aMi);
  }
  using Map = MechanismMap<typename D::Loops>;
  if constexpr (Map::NS > 0) {
    computeJointJacobians(full, data, q_assembly);
    computeLoopJacobian(full, data, lm, ld);
    Map map;
    if (!map.compute(lm, ld)) return false;
    for (int s = 0; s < Map::NS; ++s) {
      Scalar box = 0;
      for (int a = 0; a < Map::NAP; ++a) box += std::abs(map.M(a, s)) * full.effortLimit[Map::motor_v[std::size_t(a)]];
      const int k = Map::serial_v[std::size_t(s)];
      const int body = Full::bodyOfV(k);
      m.effortLimit[S::idx_v[std::size_t(ST::full_to_serial[std::size_t(body)])] + (k - Full::idx_v[std::size_t(body)])] = box;
    }
  }
  return true;
}

/// The serial part of a full state (free-flyer and serial joints).
template <class Loops>
void serialState(const Vec<Loops::Tree::NQ>& q, const Vec<Loops::Tree::NV>& v, Vec<SerialTree_t<Loops>::NQ>& qs,
                 Vec<SerialTree_t<Loops>::NV>& vs) {
  using Full = typename Loops::Tree;
  using ST = SerialTree<Loops>;
  using S = typename ST::type;
  for (int i = 0; i < S::NB; ++i) {
    const auto s = std::size_t(i);
    const auto b = std::size_t(ST::serial_to_full[s]);
    for (int j = 0; j < S::nqs[s]; ++j) qs[S::idx_q[s] + j] = q[Full::idx_q[b] + j];
    for (int j = 0; j < S::nvs[s]; ++j) vs[S::idx_v[s] + j] = v[Full::idx_v[b] + j];
  }
}

}  // namespace spwbc::wbc
