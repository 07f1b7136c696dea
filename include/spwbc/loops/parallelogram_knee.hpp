#pragma once
/// @file parallelogram_knee.hpp
/// The parallelogram knee (loop L_1 of the paper's Fig. 2, [25]): a motor on the thigh at M turns
/// a crank M→C of length r; a coupler C→S of length |M - K| drives an arm K→S of the same length r
/// on the shank, which turns about the knee axis K. All four axes are parallel (y). With
/// MC ∥ KS and CS ∥ MK the four-bar is a parallelogram, so
///     knee angle = motor angle,   coupler angle (relative to the crank) = -motor angle,
/// a unit transmission: q̇_knee = q̇_motor and τ_knee = τ_motor. It is singular only when the crank
/// is collinear with MK (change point); choose crank_zero_dir so the knee range avoids it.
///
///   ParallelogramKnee<Thigh, First>  bodies First .. First+2 below body Thigh:
///     First+0 knee     revolute a  passive  serial    (shank)
///     First+1 motor    revolute a  actuated parallel  (crank)
///     First+2 coupler  revolute a  passive  parallel
///   closure: RevoluteClosure<coupler, knee> (hinge axis a, 5 rows; the loop is planar, so only
///   2 of the 5 rows are independent: LoopModel::rank_forward = rank_inverse = 2).
/// The common axis a is ParallelogramKneeGeometry::axis (thigh frame, default y); the points and
/// the crank direction must lie in a plane ⟂ a. The bodies' inertias are the user's
/// (ParallelogramKneeInertias; kneeBoxInertias gives simple boxes), the limits per joint.
///
/// How the reference biped collapses it (robots/biped.hpp): because the transmission is the
/// identity at every angle, the loop adds no kinematic coupling: the biped models the knee as one
/// actuated serial revolute joint (body `knee`) whose motor torque is the knee torque, and lumps
/// the crank and coupler masses (tens of grams) into the thigh and shank. The full loop is kept
/// here to verify that equivalence (tests/loops) and for robots whose knee linkage is not a
/// parallelogram.
#include <cmath>

#include "spwbc/loops/mechanism.hpp"
#include "spwbc/model/model.hpp"

namespace spwbc {

struct ParallelogramKneeGeometry {
  Vector3 knee_center = Vector3(0, 0, -0.40);   ///< K, thigh frame
  Vector3 motor_pivot = Vector3(0, 0, -0.32);   ///< M, thigh frame (ground link M - K)
  Vector3 axis = Vector3::UnitY();              ///< the four hinge axes, thigh frame (unit, ⟂ MK)
  Scalar crank_length = 0.05;                   ///< r (crank and shank arm)
  /// Crank and shank-arm direction at angle 0 (⟂ axis). 0.42 rad from MK: the knee range [0, 2.3]
  /// keeps ≥ 0.42 rad from both change points.
  Vector3 crank_zero_dir = Vector3(std::sin(0.42), 0, std::cos(0.42));
  Scalar knee_limits[2] = {0.0, 2.3};
  Scalar motor_limits[2] = {-0.1, 2.4};  ///< the crank's range [rad] (the knee's ± 0.1 by default)
  Scalar motor_velocity = 15;            ///< [rad/s] (also the knee's and the coupler's)
  Scalar motor_effort = 200;             ///< [N·m]
};

/// Spatial inertias of the knee's bodies, each about its body-frame origin in body axes (the
/// user's; addToModel copies them).
struct ParallelogramKneeInertias {
  Inertia shank;    ///< knee body (the shank with its arm K → S)
  Inertia crank;    ///< motor body (M → C)
  Inertia coupler;  ///< coupler body (C → S)
};

/// Simple inertias: the shank as a 2.6 kg box below K, crank and coupler as slender links of
/// link_mass with their centres halfway along.
inline ParallelogramKneeInertias kneeBoxInertias(const ParallelogramKneeGeometry& g, Scalar shank_mass = 2.6,
                                                 Scalar link_mass = 0.03) {
  ParallelogramKneeInertias in;
  in.shank = Inertia::FromMassComInertia(shank_mass, Vector3(0, 0, -0.12), Vector3(0.03, 0.03, 0.004).asDiagonal());
  in.crank = Inertia::FromMassComInertia(link_mass, 0.5 * g.crank_length * g.crank_zero_dir,
                                         Vector3::Constant(1e-6).asDiagonal());
  in.coupler = Inertia::FromMassComInertia(link_mass, 0.5 * (g.knee_center - g.motor_pivot),
                                           Vector3::Constant(1e-6).asDiagonal());
  return in;
}

template <int Thigh, int First>
struct ParallelogramKnee {
  static constexpr int thigh = Thigh, knee = First, motor = First + 1, coupler = First + 2;
  using Links = std::tuple<Link<JointRevolute, Thigh, Actuation::Passive, Mechanism::Serial>,
                           Link<JointRevolute, Thigh, Actuation::Actuated, Mechanism::Parallel>,
                           Link<JointRevolute, First + 1, Actuation::Passive, Mechanism::Parallel>>;
  using Closures = std::tuple<RevoluteClosure<First + 2, First>>;

  /// Closure frame rotation: its z (the hinge axis) along `axis` (for y: x, -z, y).
  static Matrix3 hingeFrame(const Vector3& axis = Vector3::UnitY()) {
    const Vector3 z = axis.normalized();
    const Vector3 a = std::abs(z.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitZ();
    Matrix3 R;
    R.col(0) = (a - a.dot(z) * z).normalized();
    R.col(1) = z.cross(R.col(0));
    R.col(2) = z;
    return R;
  }

  /// The template's links must be bodies First, First + 1, ... of Tree (mechanism.hpp).
  template <class Tree>
  static constexpr void checkPlacement() {
    static_assert(linksPlacedAt<Tree, First, Links>(),
                  "ParallelogramKnee<Thigh, First>: its three Links must be bodies First .. First+2 of the tree; "
                  "append them where the tree has First bodies");
  }

  /// Placements, axes, the user's inertias and the limits of the knee's three bodies.
  template <class Tree>
  static void addToModel(Model<Tree>& m, const ParallelogramKneeGeometry& g, const ParallelogramKneeInertias& in) {
    checkPlacement<Tree>();
    const Vector3 a = g.axis.normalized();
    m.setJoint(knee, SE3(Matrix3::Identity(), g.knee_center), a, in.shank);
    m.setJoint(motor, SE3(Matrix3::Identity(), g.motor_pivot), a, in.crank);
    m.setJoint(coupler, SE3(Matrix3::Identity(), g.crank_length * g.crank_zero_dir), a, in.coupler);
    m.setJointLimits(knee, g.knee_limits[0], g.knee_limits[1], g.motor_velocity, 0);
    m.setJointLimits(motor, g.motor_limits[0], g.motor_limits[1], g.motor_velocity, g.motor_effort);
    m.setJointLimits(coupler, -g.knee_limits[1] - 0.1, -g.knee_limits[0] + 0.1, g.motor_velocity, 0);
  }
  /// The same with kneeBoxInertias(g, shank_mass, link_mass).
  template <class Tree>
  static void addToModel(Model<Tree>& m, const ParallelogramKneeGeometry& g, Scalar shank_mass = 2.6,
                         Scalar link_mass = 0.03) {
    addToModel(m, g, kneeBoxInertias(g, shank_mass, link_mass));
  }

  template <class LS>
  static void addToLoopModel(LoopModel<LS>& lm, int loop, const ParallelogramKneeGeometry& g,
                             const char* name = "knee_parallelogram") {
    checkPlacement<typename LS::Tree>();
    static_assert(containsClosures<LS, Closures>(), "ParallelogramKnee<Thigh, First>: the loop set lacks its Closure");
    const std::size_t l = std::size_t(loop);
    const Matrix3 H = hingeFrame(g.axis);
    lm.predPlacement[l] = SE3(H, g.knee_center - g.motor_pivot);    // coupler end S
    lm.succPlacement[l] = SE3(H, g.crank_length * g.crank_zero_dir);  // shank arm end S
    lm.names[l] = name;
  }
};

/// A parallelogram knee alone on a fixed thigh (body 0): bodies knee 1, motor 2, coupler 3.
struct ParallelogramKneeStandalone {
  using Mech = ParallelogramKnee<0, 1>;
  using Tree = AppendLinks_t<spwbc::Tree<Link<JointFixed, -1, Actuation::Unactuated>>, Mech::Links>;
  using Loops = MakeLoopSet_t<Tree, Mech::Closures>;
  static Model<Tree> makeModel(const ParallelogramKneeGeometry& g) {
    Model<Tree> m;
    m.names[0] = "thigh";
    m.names[1] = "knee";
    m.names[2] = "knee_motor";
    m.names[3] = "knee_coupler";
    m.inertia[0] = Inertia::FromMassComInertia(4.5, Vector3(0, 0, -0.15), Vector3(0.06, 0.06, 0.008).asDiagonal());
    Mech::addToModel(m, g);
    return m;
  }
  static LoopModel<Loops> makeLoops(const ParallelogramKneeGeometry& g) {
    LoopModel<Loops> lm;
    Mech::addToLoopModel(lm, 0, g);
    return lm;
  }
};

}  // namespace spwbc
