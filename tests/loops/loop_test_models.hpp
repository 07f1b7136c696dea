#pragma once
// Test models for the loops layer: a planar four-bar (revolute closure), random trees closed by
// weld / revolute closures at a given configuration, and exact curves q(t) = q0 ⊕ ξ(t) with their
// true velocities (for finite-difference checks of φ̇ = J_l v and of d/dt(J_l v) = J_l v̇ - γ).
#include <cmath>
#include <numbers>
#include <random>

#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/loops/loops.hpp"

namespace spwbc::test {

// ------------------------------------------------------------------------------------------------
// Planar four-bar in the x-z plane, all axes y: ground A (origin) – D, crank AB (actuated),
// coupler BC, rocker DC; the cut is a revolute closure at C between the coupler and the rocker.
struct FourBar {
  // 0 ground (fixed), 1 crank, 2 coupler, 3 rocker
  using Tree = spwbc::Tree<Link<JointFixed, -1, Actuation::Unactuated>,
                           Link<JointRevolute, 0, Actuation::Actuated, Mechanism::Parallel>,
                           Link<JointRevolute, 1, Actuation::Passive, Mechanism::Parallel>,
                           Link<JointRevolute, 0, Actuation::Passive, Mechanism::Serial>>;
  using Loops = LoopSet<Tree, RevoluteClosure<2, 3>>;
  static constexpr Scalar a = 0.10, b = 0.35, c = 0.20, d = 0.30;  // crank, coupler, rocker, ground
  static constexpr Scalar alpha0 = 1.0;                             // crank angle at assembly (from +x, about -y)

  static Vector3 inPlane(Scalar x, Scalar z) { return Vector3(x, 0, z); }
  static Matrix3 Ry(Scalar t) { return Eigen::AngleAxis<Scalar>(t, Vector3::UnitY()).toRotationMatrix(); }
  static Vector3 A() { return Vector3::Zero(); }
  static Vector3 D() { return inPlane(d, 0); }
  static Vector3 B0() { return a * inPlane(std::cos(alpha0), std::sin(alpha0)); }
  /// Intersection of circles (p1, r1), (p2, r2) in the x-z plane; `side` picks the branch by the
  /// sign of ((X - p1) × (p2 - p1))·y.
  static bool circles(const Vector3& p1, Scalar r1, const Vector3& p2, Scalar r2, Scalar side, Vector3& X) {
    const Vector3 e = p2 - p1;
    const Scalar L = e.norm();
    if (L > r1 + r2 || L < std::abs(r1 - r2)) return false;
    const Scalar x = (L * L + r1 * r1 - r2 * r2) / (2 * L);
    const Scalar h = std::sqrt(std::max(Scalar(0), r1 * r1 - x * x));
    const Vector3 u = e / L;
    const Vector3 n = Vector3::UnitY().cross(u);  // in-plane normal
    const Vector3 Xp = p1 + x * u + h * n, Xm = p1 + x * u - h * n;
    X = ((Xp - p1).cross(e)).y() * side >= 0 ? Xp : Xm;
    return true;
  }
  /// Assembly position of C: the upper intersection.
  static Vector3 C0() {
    Vector3 Xp = Vector3::Zero(), Xm = Vector3::Zero();
    circles(B0(), b, D(), c, 1.0, Xp);
    circles(B0(), b, D(), c, -1.0, Xm);
    return Xp.z() > Xm.z() ? Xp : Xm;
  }
  static Scalar side0() { return ((C0() - B0()).cross(D() - B0())).y() >= 0 ? 1.0 : -1.0; }
  /// Signed rotation about +y taking u to w (both in the x-z plane).
  static Scalar angleY(const Vector3& u, const Vector3& w) { return std::atan2(u.cross(w).y(), u.dot(w)); }

  static Model<Tree> makeModel() {
    Model<Tree> m;
    m.names = {"ground", "crank", "coupler", "rocker"};
    const Vector3 Y = Vector3::UnitY();
    m.jointPlacement[1] = SE3(Matrix3::Identity(), A());
    m.jointPlacement[2] = SE3(Matrix3::Identity(), B0());
    m.jointPlacement[3] = SE3(Matrix3::Identity(), D());
    for (int i = 1; i < 4; ++i) {
      m.axis[std::size_t(i)] = Y;
      m.inertia[std::size_t(i)] = Inertia::FromMassComInertia(0.1, Vector3(0.01, 0, 0.01), Matrix3::Identity() * 1e-4);
    }
    return m;
  }
  static LoopModel<Loops> makeLoops() {
    LoopModel<Loops> lm;
    const Matrix3 H = ParallelogramKnee<0, 1>::hingeFrame();
    lm.predPlacement[0] = SE3(H, C0() - B0());
    lm.succPlacement[0] = SE3(H, C0() - D());
    lm.names[0] = "four_bar_C";
    return lm;
  }
  /// Analytic FK: coupler (relative) and rocker angles for crank angle θ (rotation about y).
  static bool forward(Scalar theta, Scalar& coupler, Scalar& rocker) {
    const Vector3 B = Ry(theta) * B0();
    Vector3 C;
    if (!circles(B, b, D(), c, side0(), C)) return false;
    rocker = angleY(C0() - D(), C - D());
    coupler = angleY(C0() - B0(), C - B) - theta;
    return true;
  }
  /// Analytic IK: crank and coupler angles for rocker angle ψ.
  static bool inverse(Scalar psi, Scalar& crank, Scalar& coupler) {
    const Vector3 C = D() + Ry(psi) * (C0() - D());
    // B on the circles (A, a) and (C, b), on the branch of the assembly.
    const Scalar s0 = ((B0() - A()).cross(C0() - A())).y() >= 0 ? 1.0 : -1.0;
    Vector3 B;
    if (!circles(A(), a, C, b, s0, B)) return false;
    crank = angleY(B0(), B);
    coupler = angleY(C0() - B0(), C - B) - crank;
    return true;
  }
};

// ------------------------------------------------------------------------------------------------
// A floating tree with two branches that a closure of kind K joins; closed at a chosen q* by
// construction of the successor placement.
template <ClosureKind K>
struct BranchPair {
  // 0 base free-flyer, 1 spherical (actuated? passive), 2 revolute, 3 revolute, 4 revolute, 5 spherical
  using Tree = spwbc::Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>,
                           Link<JointSpherical, 0, Actuation::Passive, Mechanism::Parallel>,
                           Link<JointRevolute, 1, Actuation::Actuated, Mechanism::Parallel>,
                           Link<JointRevolute, 0, Actuation::Actuated, Mechanism::Serial>,
                           Link<JointRevolute, 3, Actuation::Passive, Mechanism::Parallel>,
                           Link<JointSpherical, 4, Actuation::Passive, Mechanism::Parallel>>;
  using Loops = LoopSet<Tree, Closure<K, 2, 5>>;

  template <class URBG>
  static Model<Tree> makeModel(URBG& rng) {
    std::uniform_real_distribution<Scalar> u(-1, 1);
    Model<Tree> m;
    for (int i = 0; i < Tree::NB; ++i) {
      m.jointPlacement[std::size_t(i)] =
          SE3(exp3(Vector3(u(rng), u(rng), u(rng))), 0.3 * Vector3(u(rng), u(rng), u(rng)));
      m.axis[std::size_t(i)] = Vector3(u(rng), u(rng), u(rng)).normalized();
      m.inertia[std::size_t(i)] = Inertia::FromMassComInertia(1.0, Vector3(0.1, 0, 0), Matrix3::Identity() * 0.01);
    }
    return m;
  }
  /// Loop model closed at q (twist about the hinge axis for revolute closures).
  template <class URBG>
  static LoopModel<Loops> makeLoopsClosedAt(const Model<Tree>& m, Data<Tree>& data, const Vec<Tree::NQ>& q,
                                            URBG& rng) {
    std::uniform_real_distribution<Scalar> u(-1, 1);
    LoopModel<Loops> lm;
    lm.predPlacement[0] = SE3(exp3(Vector3(u(rng), u(rng), u(rng))), 0.2 * Vector3(u(rng), u(rng), u(rng)));
    forwardKinematics(m, data, q);
    const SE3 oMp = data.oMi[2] * lm.predPlacement[0];
    SE3 twist;
    if (K == ClosureKind::Revolute) twist.R = exp3(Vector3(0, 0, 0.7));
    lm.succPlacement[0] = data.oMi[5].actInv(oMp * twist);
    return lm;
  }
};

// ------------------------------------------------------------------------------------------------
/// Right Jacobian of SO(3): body angular velocity of t ↦ R0 exp(ξ(t)) is Jr(ξ) ξ̇.
inline Matrix3 rightJacobianSO3(const Vector3& xi) {
  const Scalar t = xi.norm();
  const Matrix3 S = skew(xi);
  if (t < 1e-6) return Matrix3::Identity() - 0.5 * S + S * S / 6.0;
  return Matrix3::Identity() - (1 - std::cos(t)) / (t * t) * S + (t - std::sin(t)) / (t * t * t) * S * S;
}

/// The curve q(t) = q0 ⊕ ξ(t), ξ(t) = t v0 + t²/2 c, and its exact tangent velocity v(t).
template <class Tree>
struct Curve {
  Vec<Tree::NQ> q0;
  Vec<Tree::NV> v0, c;
  void at(const Model<Tree>& model, Scalar t, Vec<Tree::NQ>& q, Vec<Tree::NV>& v) const {
    const Vec<Tree::NV> xi = t * v0 + 0.5 * t * t * c, xid = v0 + t * c;
    integrate(model, q0, xi, q);
    v = xid;
    staticFor<Tree::NB>([&](auto I) {
      constexpr int i = I;
      using J = typename Tree::template JointAt<i>;
      constexpr int iv = Tree::idx_v[i];
      if constexpr (J::kind == JointKind::Spherical) {
        v.template segment<3>(iv) = rightJacobianSO3(xi.template segment<3>(iv)) * xid.template segment<3>(iv);
      } else if constexpr (J::kind == JointKind::FreeFlyer) {
        const Vector3 xw = xi.template segment<3>(iv);
        v.template segment<3>(iv) = rightJacobianSO3(xw) * xid.template segment<3>(iv);
        v.template segment<3>(iv + 3) = exp3(xw).transpose() * xid.template segment<3>(iv + 3);
      }
    });
  }
  /// v̇(0) (the free-flyer's body-frame linear velocity turns: c_lin - ω × v_lin).
  Vec<Tree::NV> acceleration0() const {
    Vec<Tree::NV> a = c;
    staticFor<Tree::NB>([&](auto I) {
      constexpr int i = I;
      using J = typename Tree::template JointAt<i>;
      constexpr int iv = Tree::idx_v[i];
      if constexpr (J::kind == JointKind::FreeFlyer)
        a.template segment<3>(iv + 3) -= Vector3(v0.template segment<3>(iv)).cross(Vector3(v0.template segment<3>(iv + 3)));
    });
    return a;
  }
};

}  // namespace spwbc::test
