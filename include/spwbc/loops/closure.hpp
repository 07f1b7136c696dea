#pragma once
/// @file closure.hpp
/// Closed-loop joints (Sec. II-A/B of the paper): a loop joint l_k joins a predecessor body p and a
/// successor body s of the spanning tree. Each side carries a constant closure frame (placement in
/// the body frame); the loop joint is the relative motion of the successor's closure frame w.r.t.
/// the predecessor's. The constraint-force subspace T_lk (eq. 3) selects the rows that the loop
/// joint does NOT allow:
///
///   SphericalClosure  ball joint:      T = translations                       NC = 3
///   RevoluteClosure   hinge about z:   T = rotations about x, y + translations NC = 5
///                     (z of the closure frames is the hinge axis)
///   WeldClosure       rigid joint:     T = everything                         NC = 6
///
/// Rows are ordered [rotational; translational], like spatial vectors. Every row is expressed in
/// world-aligned axes at the closure point, except the two rotational rows of a revolute closure,
/// which are the x/y axes of the predecessor's closure frame (they cannot be world-aligned: the
/// constraint subspace turns with the predecessor). See docs/loops.md.
#include <cstdint>

#include "spwbc/config.hpp"

namespace spwbc {

enum class ClosureKind : std::uint8_t { Spherical, Revolute, Weld };

constexpr const char* to_string(ClosureKind k) {
  switch (k) {
    case ClosureKind::Spherical: return "spherical";
    case ClosureKind::Revolute: return "revolute";
    case ClosureKind::Weld: return "weld";
  }
  return "unknown";
}

/// Number of constraint rows (dimension of T_lk) of a closure kind.
constexpr int closureRows(ClosureKind k) {
  return k == ClosureKind::Spherical ? 3 : (k == ClosureKind::Revolute ? 5 : 6);
}

/// A closed-loop joint between bodies `Pred` and `Succ` of a tree (body indices, compile time).
template <ClosureKind K, int Pred, int Succ>
struct Closure {
  static_assert(Pred >= 0 && Succ >= 0 && Pred != Succ, "a closure joins two different bodies");
  static constexpr ClosureKind kind = K;
  static constexpr int pred = Pred;                 ///< predecessor body p
  static constexpr int succ = Succ;                 ///< successor body s
  static constexpr int NC = closureRows(K);         ///< rows of T_lk
  static constexpr int NROT = NC - 3;               ///< rotational rows (0, 2 or 3), first
};

/// Ball-joint closure: the two closure points coincide (3 rows).
template <int Pred, int Succ>
using SphericalClosure = Closure<ClosureKind::Spherical, Pred, Succ>;
/// Hinge closure about the common z axis of the two closure frames (5 rows).
template <int Pred, int Succ>
using RevoluteClosure = Closure<ClosureKind::Revolute, Pred, Succ>;
/// Rigid closure: the two closure frames coincide (6 rows).
template <int Pred, int Succ>
using WeldClosure = Closure<ClosureKind::Weld, Pred, Succ>;

}  // namespace spwbc
