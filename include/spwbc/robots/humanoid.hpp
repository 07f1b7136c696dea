#pragma once
/// @file humanoid.hpp
/// The second reference robot: a humanoid of about 1.6 m and 60 kg built from the library's
/// mechanism templates (loops/mechanism.hpp). Its legs are the reference biped's (same dimensions,
/// robots/biped.hpp) except that each knee is driven through the parallelogram-knee template
/// (motor on the thigh, loops/parallelogram_knee.hpp); the ankles are the 2RSS-1U template
/// (loops/ankle_2rss1u.hpp); two 4-DoF arms hang from the torso.
///
/// Spanning tree, 33 bodies, nq = 51, nv = 46:
///   0  pelvis (pelvis + torso + head)  free-flyer                (floating base)
///   per leg (left 1..12, right 13..24), offsets o = 0 / 12:
///   o+1  hip_yaw       revolute z  actuated  serial
///   o+2  hip_roll      revolute x  actuated  serial
///   o+3  hip_pitch     revolute y  actuated  serial    (thigh)
///   o+4  knee          revolute y  passive   serial    (shank)           ParallelogramKnee<o+3, o+4>
///   o+5  knee_motor    revolute y  actuated  parallel  (crank on the thigh)
///   o+6  knee_coupler  revolute y  passive   parallel
///   o+7  ankle_pitch   revolute y  passive   serial    (U-joint cross)   Ankle2RSS1U<o+4, o+7>
///   o+8  ankle_roll    revolute x  passive   serial    (foot)
///   o+9  motor_a, o+10 rod_a (spherical), o+11 motor_b, o+12 rod_b (spherical)   parallel
///   per arm (left 25..28, right 29..32): shoulder_pitch y, shoulder_roll x, shoulder_yaw z (upper
///   arm), elbow y (forearm + hand); actuated serial.
/// Loops (humanoid_loops.hpp): per leg RevoluteClosure<knee_coupler, knee> (5 rows, rank 2: the
/// parallelogram is planar) and the ankle's two SphericalClosure<rod, foot> (3 rows each):
/// NC = 22, structural rank 16. All loops close at the neutral configuration (every angle zero).
#include <numbers>
#include <tuple>

#include "spwbc/loops/ankle_2rss1u.hpp"
#include "spwbc/loops/parallelogram_knee.hpp"
#include "spwbc/model/configuration.hpp"
#include "spwbc/model/data.hpp"
#include "spwbc/robots/biped.hpp"

namespace spwbc::robots {

namespace detail {
/// One humanoid leg below body Pelvis, its first body (hip yaw) at index First: 12 bodies.
template <int Pelvis, int First>
struct HumanoidLeg {
  static constexpr int hip_yaw = First, hip_roll = First + 1, hip_pitch = First + 2;
  using Knee = ParallelogramKnee<First + 2, First + 3>;
  using Ankle = Ankle2RSS1U<First + 3, First + 6>;
  using Hip = std::tuple<Link<JointRevolute, Pelvis, Actuation::Actuated>, Link<JointRevolute, First, Actuation::Actuated>,
                         Link<JointRevolute, First + 1, Actuation::Actuated>>;
  using Links = decltype(std::tuple_cat(Hip{}, typename Knee::Links{}, typename Ankle::Links{}));
  using Closures = decltype(std::tuple_cat(typename Knee::Closures{}, typename Ankle::Closures{}));
  static constexpr int NB = 12;
};
/// One 4-DoF arm (shoulder pitch, roll, yaw, elbow) below body Torso, first body at First.
template <int Torso, int First>
struct HumanoidArm {
  using Links = std::tuple<Link<JointRevolute, Torso, Actuation::Actuated>, Link<JointRevolute, First, Actuation::Actuated>,
                           Link<JointRevolute, First + 1, Actuation::Actuated>,
                           Link<JointRevolute, First + 2, Actuation::Actuated>>;
  static constexpr int NB = 4;
};
}  // namespace detail

using HumanoidLegL = detail::HumanoidLeg<0, 1>;
using HumanoidLegR = detail::HumanoidLeg<0, 13>;
using HumanoidArmL = detail::HumanoidArm<0, 25>;
using HumanoidArmR = detail::HumanoidArm<0, 29>;

using HumanoidTree =
    AppendLinks_t<Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>>,
                  decltype(std::tuple_cat(HumanoidLegL::Links{}, HumanoidLegR::Links{}, HumanoidArmL::Links{},
                                          HumanoidArmR::Links{}))>;
using HumanoidModel = Model<HumanoidTree>;
using HumanoidData = Data<HumanoidTree>;

static_assert(HumanoidTree::NB == 33 && HumanoidTree::NQ == 51 && HumanoidTree::NV == 46);
static_assert(HumanoidTree::NV_ACTUATED == 20 && HumanoidTree::NV_PASSIVE == 20);
static_assert(HumanoidTree::NV_SERIAL == 20 && HumanoidTree::NV_PARALLEL == 20);

/// Body indices of the humanoid (index 0 left, 1 right).
struct HumanoidBodies {
  static constexpr int pelvis = 0, torso = 0;  ///< pelvis, torso and head are one body
  static constexpr int hip_yaw[2] = {HumanoidLegL::hip_yaw, HumanoidLegR::hip_yaw};
  static constexpr int hip_roll[2] = {HumanoidLegL::hip_roll, HumanoidLegR::hip_roll};
  static constexpr int hip_pitch[2] = {HumanoidLegL::hip_pitch, HumanoidLegR::hip_pitch};
  static constexpr int knee[2] = {HumanoidLegL::Knee::knee, HumanoidLegR::Knee::knee};
  static constexpr int knee_motor[2] = {HumanoidLegL::Knee::motor, HumanoidLegR::Knee::motor};
  static constexpr int knee_coupler[2] = {HumanoidLegL::Knee::coupler, HumanoidLegR::Knee::coupler};
  static constexpr int ankle_pitch[2] = {HumanoidLegL::Ankle::pitch, HumanoidLegR::Ankle::pitch};
  static constexpr int ankle_roll[2] = {HumanoidLegL::Ankle::roll, HumanoidLegR::Ankle::roll};
  static constexpr int motor_a[2] = {HumanoidLegL::Ankle::motor[0], HumanoidLegR::Ankle::motor[0]};
  static constexpr int rod_a[2] = {HumanoidLegL::Ankle::rod[0], HumanoidLegR::Ankle::rod[0]};
  static constexpr int motor_b[2] = {HumanoidLegL::Ankle::motor[1], HumanoidLegR::Ankle::motor[1]};
  static constexpr int rod_b[2] = {HumanoidLegL::Ankle::rod[1], HumanoidLegR::Ankle::rod[1]};
  static constexpr int foot[2] = {ankle_roll[0], ankle_roll[1]};  ///< the foot is the ankle-roll body
  static constexpr int shoulder_pitch[2] = {25, 29}, shoulder_roll[2] = {26, 30}, shoulder_yaw[2] = {27, 31};
  static constexpr int elbow[2] = {28, 32};
  static constexpr int hand[2] = {elbow[0], elbow[1]};  ///< the hand is on the forearm (elbow body)
};
static_assert(HumanoidBodies::rod_b[1] + 1 == HumanoidBodies::shoulder_pitch[0] &&
              HumanoidBodies::elbow[1] + 1 == HumanoidTree::NB);

inline constexpr const char* kHumanoidNames[33] = {
    "pelvis",
    "l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_knee_motor", "l_knee_coupler",
    "l_ankle_pitch", "l_ankle_roll", "l_motor_a", "l_rod_a", "l_motor_b", "l_rod_b",
    "r_hip_yaw", "r_hip_roll", "r_hip_pitch", "r_knee", "r_knee_motor", "r_knee_coupler",
    "r_ankle_pitch", "r_ankle_roll", "r_motor_a", "r_rod_a", "r_motor_b", "r_rod_b",
    "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow",
    "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow"};

/// Arm dimensions [m] (legs: BipedDimensions).
struct HumanoidArmDimensions {
  static constexpr Scalar shoulder_y = 0.20, shoulder_z = 0.40;  ///< shoulder centre in the pelvis frame
  static constexpr Scalar roll_y = 0.03, yaw_z = -0.05;          ///< roll / yaw joints below the shoulder
  static constexpr Scalar upper_arm = 0.25, forearm = 0.24;      ///< elbow below the yaw joint; hand below the elbow
  static constexpr Scalar knee_motor_above = 0.08;               ///< knee motor pivot above the knee axis
};

/// Parameters of the humanoid that are not in Model: mechanism geometry, contact vertices, hands.
struct HumanoidGeometry {
  ParallelogramKneeGeometry knee[2];
  Ankle2RSS1UGeometry ankle[2];
  Vector3 foot_vertices[4];  ///< sole vertices in the foot frame (4 per foot, eq. 15)
  Scalar friction = 0.6;     ///< μ of the friction pyramid
  Scalar sole_height;        ///< sole below the ankle centre
  Vector3 hand[2];           ///< hand point in the elbow (forearm) frame
};

inline HumanoidGeometry humanoidGeometry() {
  using D = BipedDimensions;
  using A = HumanoidArmDimensions;
  HumanoidGeometry g;
  const BipedGeometry bg = bipedGeometry();
  for (int side = 0; side < 2; ++side) {
    g.knee[side].knee_center = Vector3(0, 0, -D::thigh);
    g.knee[side].motor_pivot = Vector3(0, 0, -D::thigh + A::knee_motor_above);
    g.ankle[side] = referenceAnkleGeometry(side);  // the biped's (robots/biped.hpp)
    g.hand[side] = Vector3(0, 0, -A::forearm);
  }
  for (int k = 0; k < 4; ++k) g.foot_vertices[k] = bg.foot_vertices[k];
  g.friction = bg.friction;
  g.sole_height = bg.sole_height;
  return g;
}

/// Builds the humanoid Model (placements, axes, inertias, limits, names). Total mass 60.0 kg.
inline HumanoidModel makeHumanoidModel() {
  using A = HumanoidArmDimensions;
  using B = HumanoidBodies;
  HumanoidModel m;
  const HumanoidGeometry geo = humanoidGeometry();
  for (int i = 0; i < HumanoidTree::NB; ++i) m.names[std::size_t(i)] = kHumanoidNames[i];

  // Pelvis + torso + head: 30.7 kg, CoM 0.25 m above the pelvis origin.
  m.inertia[0] = detail::boxLike(30.7, Vector3(0, 0, 0.25), 1.30, 1.10, 0.55);
  m.lowerPositionLimit.head<7>() << -1, -1, 0.5, -1, -1, -1, -1;
  m.upperPositionLimit.head<7>() << 1, 1, 1.2, 1, 1, 1, 1;
  m.velocityLimit.head<6>().setConstant(10);

  const Vector3 X = Vector3::UnitX(), Y = Vector3::UnitY(), Z = Vector3::UnitZ();
  auto set = [&](int body, const Vector3& pos, const Vector3& axis, const Inertia& Y_) {
    m.setJoint(body, SE3(Matrix3::Identity(), pos), axis, Y_);
  };
  for (int side = 0; side < 2; ++side) {
    const Scalar s = side == 0 ? 1.0 : -1.0;
    detail::addReferenceHip(m, side, B::hip_yaw[side], B::hip_roll[side], B::hip_pitch[side]);  // the biped's
    // Knee (shank 2.6 kg, crank and coupler 30 g each) and ankle: the templates.
    auto mechanisms = [&](auto leg) {
      using Leg = decltype(leg);
      Leg::Knee::addToModel(m, geo.knee[side]);
      Leg::Ankle::addToModel(m, geo.ankle[side], ankleBoxInertias(geo.ankle[side]));  // the biped's masses
    };
    if (side == 0) mechanisms(HumanoidLegL{});
    else mechanisms(HumanoidLegR{});
    // Arm: 2.5 kg (shoulder 0.4 + 0.4, upper arm 1.0, forearm + hand 0.7).
    set(B::shoulder_pitch[side], Vector3(0, s * A::shoulder_y, A::shoulder_z), Y, detail::boxLike(0.4, Vector3::Zero(), 4e-4, 4e-4, 4e-4));
    set(B::shoulder_roll[side], Vector3(0, s * A::roll_y, 0), X, detail::boxLike(0.4, Vector3(0, 0, -0.02), 4e-4, 4e-4, 4e-4));
    set(B::shoulder_yaw[side], Vector3(0, 0, A::yaw_z), Z, detail::boxLike(1.0, Vector3(0, 0, -0.10), 6e-3, 6e-3, 8e-4));
    set(B::elbow[side], Vector3(0, 0, -A::upper_arm), Y, detail::boxLike(0.7, Vector3(0, 0, -0.10), 4e-3, 4e-3, 5e-4));
    m.setJointLimits(B::shoulder_pitch[side], -3.0, 1.5, 12, 40);
    m.setJointLimits(B::shoulder_roll[side], side == 0 ? -0.2 : -2.5, side == 0 ? 2.5 : 0.2, 12, 40);
    m.setJointLimits(B::shoulder_yaw[side], -1.5, 1.5, 12, 20);
    m.setJointLimits(B::elbow[side], -2.3, 0.0, 12, 30);
  }
  return m;
}

/// Neutral configuration: every joint angle zero, identity quaternions (all loops closed), pelvis
/// at the straight-leg standing height. A kinematic singularity of the legs (straight knees).
inline Vec<HumanoidTree::NQ> humanoidNeutralConfiguration() {
  Vec<HumanoidTree::NQ> q = Vec<HumanoidTree::NQ>::Zero();
  q[2] = bipedGeometry().standing_height;
  q[6] = 1.0;
  for (int s = 0; s < 2; ++s)
    for (int b : {HumanoidBodies::rod_a[s], HumanoidBodies::rod_b[s]}) q[HumanoidTree::idx_q[std::size_t(b)] + 3] = 1.0;
  return q;
}

}  // namespace spwbc::robots
