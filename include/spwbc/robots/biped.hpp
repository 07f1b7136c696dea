#pragma once
/// @file biped.hpp
/// The reference biped (the embedded default, ../docs/model.md): modelled after the paper's robot,
/// about 1.55 m and 60 kg, arms and head lumped into the pelvis/torso body.
///
/// Spanning tree (Fig. 2), 21 bodies, nq = 7 + 2·16 = 39, nv = 6 + 2·14 = 34:
///   0  pelvis            free-flyer                      (floating base)
///   per leg (left 1..10, right 11..20), offsets o = 0 / 10:
///   o+1  hip_yaw         revolute z   actuated  serial
///   o+2  hip_roll        revolute x   actuated  serial
///   o+3  hip_pitch       revolute y   actuated  serial    (thigh)
///   o+4  knee            revolute y   actuated  serial    (shank; the parallelogram knee collapsed
///                                                          to an equivalent actuated joint)
///   o+5  ankle_pitch     revolute y   passive   serial    (universal-joint cross)
///   o+6  ankle_roll      revolute x   passive   serial    (foot)
///   o+7  motor_a         revolute y   actuated  parallel  (crank A on the shank, long rod)
///   o+8  rod_a           spherical    passive   parallel  (ball joint at crank A's tip)
///   o+9  motor_b         revolute y   actuated  parallel  (crank B, short rod)
///   o+10 rod_b           spherical    passive   parallel
/// Each rod's far end meets the foot at a spherical closure (3 rows): 4 loops, 12 loop rows; they
/// are closed by the loops layer (and by MuJoCo <connect> equalities in models/biped.xml). The
/// geometry is assembled at the neutral configuration (all angles zero, identity quaternions).
#include "spwbc/loops/ankle_2rss1u.hpp"
#include "spwbc/model/configuration.hpp"
#include "spwbc/model/data.hpp"

#include <numbers>
#include <tuple>

namespace spwbc::robots {

/// The 2RSS-1U ankles (loops/ankle_2rss1u.hpp): bodies 5..10 below the left knee (4), 15..20
/// below the right knee (14).
/// Their U-joint axes (pitch y, roll x) and motor axes (y) are coordinate axes: axis-typed joints.
using BipedAnkleL = Ankle2RSS1U<4, 5, JointRevoluteY, JointRevoluteX, JointRevoluteY>;
using BipedAnkleR = Ankle2RSS1U<14, 15, JointRevoluteY, JointRevoluteX, JointRevoluteY>;

namespace detail {
/// Hip yaw, roll, pitch and the knee (the parallelogram collapsed) below body Pelvis, from First.
template <int Pelvis, int First>
using BipedHipKnee = std::tuple<Link<JointRevoluteZ, Pelvis, Actuation::Actuated>,      // hip_yaw
                                Link<JointRevoluteX, First, Actuation::Actuated>,       // hip_roll
                                Link<JointRevoluteY, First + 1, Actuation::Actuated>,   // hip_pitch
                                Link<JointRevoluteY, First + 2, Actuation::Actuated>>;  // knee
}  // namespace detail

using BipedTree =
    AppendLinks_t<Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>>,                      // 0 pelvis
                  decltype(std::tuple_cat(detail::BipedHipKnee<0, 1>{}, BipedAnkleL::Links{},    // 1..10
                                          detail::BipedHipKnee<0, 11>{}, BipedAnkleR::Links{}))>;  // 11..20

using BipedModel = Model<BipedTree>;
using BipedData = Data<BipedTree>;

static_assert(BipedTree::NV == 34 && BipedTree::NQ == 39 && BipedTree::NB == 21);
static_assert(BipedTree::NV_ACTUATED == 12 && BipedTree::NV_PASSIVE == 16);
static_assert(BipedTree::NV_SERIAL == 12 && BipedTree::NV_PARALLEL == 16 && BipedTree::NV_PASSIVE_PARALLEL == 12);

/// Body indices of the reference biped.
struct BipedBodies {
  static constexpr int pelvis = 0;
  static constexpr int hip_yaw[2] = {1, 11}, hip_roll[2] = {2, 12}, hip_pitch[2] = {3, 13}, knee[2] = {4, 14};
  static constexpr int ankle_pitch[2] = {5, 15}, ankle_roll[2] = {6, 16};
  static constexpr int motor_a[2] = {7, 17}, rod_a[2] = {8, 18}, motor_b[2] = {9, 19}, rod_b[2] = {10, 20};
  static constexpr int foot[2] = {6, 16};  ///< the foot is the ankle-roll body
};

/// Geometry of one 2RSS-1U ankle in its shank (knee-body) and foot frames: the template's.
using AnkleGeometry = Ankle2RSS1UGeometry;

/// Parameters of the reference biped that are not in Model: ankle geometry, contact vertices.
struct BipedGeometry {
  Ankle2RSS1UGeometry ankle[2];  ///< left, right (limits included)
  /// Foot sole vertices in the foot frame (4 per foot, the contact points of eq. 15).
  Vector3 foot_vertices[4];
  Scalar friction = 0.6;  ///< μ of the friction pyramid (Sec. IV-B3)
  Scalar sole_height;     ///< sole below the ankle centre
  Scalar standing_height; ///< pelvis height with straight legs and flat feet
};

inline constexpr const char* kBipedNames[21] = {
    "pelvis",
    "l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle_pitch", "l_ankle_roll",
    "l_motor_a", "l_rod_a", "l_motor_b", "l_rod_b",
    "r_hip_yaw", "r_hip_roll", "r_hip_pitch", "r_knee", "r_ankle_pitch", "r_ankle_roll",
    "r_motor_a", "r_rod_a", "r_motor_b", "r_rod_b"};

namespace detail {
inline Inertia boxLike(Scalar m, const Vector3& com, Scalar ixx, Scalar iyy, Scalar izz) {
  return Inertia::FromMassComInertia(m, com, Vector3(ixx, iyy, izz).asDiagonal());
}
}  // namespace detail

/// Dimensions [m] of the reference biped.
struct BipedDimensions {
  static constexpr Scalar hip_y = 0.10, hip_yaw_z = -0.08, hip_roll_z = -0.06, hip_pitch_z = -0.04;
  static constexpr Scalar thigh = 0.40, shank = 0.38, sole = 0.06;
  static constexpr Scalar crank = 0.05, motor_y = 0.035;
  static constexpr Scalar motor_a_height = 0.30, motor_b_height = 0.20;  ///< above the ankle centre
  static constexpr Scalar attach_x = -0.05, attach_z = -0.02;            ///< on the foot, ankle frame
};

/// The 2RSS-1U ankle of the reference legs, side 0 left / 1 right (mirrored in y), limits included.
inline Ankle2RSS1UGeometry referenceAnkleGeometry(int side) {
  using D = BipedDimensions;
  const Scalar s = side == 0 ? 1.0 : -1.0;
  Ankle2RSS1UGeometry a;
  a.ujoint = Vector3(0, 0, -D::shank);
  a.crank_pivot[0] = Vector3(0, s * D::motor_y, -D::shank + D::motor_a_height);
  a.crank_pivot[1] = Vector3(0, -s * D::motor_y, -D::shank + D::motor_b_height);
  for (int i = 0; i < 2; ++i) {
    a.crank_axis[i] = Vector3::UnitY();
    a.crank_zero_dir[i] = -Vector3::UnitX();
    a.crank_length[i] = D::crank;
  }
  a.rod_length[0] = D::motor_a_height - D::attach_z;
  a.rod_length[1] = D::motor_b_height - D::attach_z;
  a.foot_attach[0] = Vector3(D::attach_x, s * D::motor_y, D::attach_z);
  a.foot_attach[1] = Vector3(D::attach_x, -s * D::motor_y, D::attach_z);
  return a;
}

inline BipedGeometry bipedGeometry() {
  using D = BipedDimensions;
  BipedGeometry g;
  for (int side = 0; side < 2; ++side) g.ankle[side] = referenceAnkleGeometry(side);
  g.foot_vertices[0] = Vector3(0.14, 0.05, -D::sole);
  g.foot_vertices[1] = Vector3(0.14, -0.05, -D::sole);
  g.foot_vertices[2] = Vector3(-0.08, 0.05, -D::sole);
  g.foot_vertices[3] = Vector3(-0.08, -0.05, -D::sole);
  g.sole_height = D::sole;
  g.standing_height = -(D::hip_yaw_z + D::hip_roll_z + D::hip_pitch_z) + D::thigh + D::shank + D::sole;
  return g;
}

namespace detail {
/// The reference leg's hip, side 0 left / 1 right: yaw, roll and pitch joints (placements, axes,
/// inertias, limits) below the pelvis. The biped's and the humanoid's.
template <class Tree>
void addReferenceHip(Model<Tree>& m, int side, int hip_yaw, int hip_roll, int hip_pitch) {
  using D = BipedDimensions;
  const Scalar s = side == 0 ? 1.0 : -1.0;
  auto at = [](const Vector3& p) { return SE3(Matrix3::Identity(), p); };
  m.setJoint(hip_yaw, at(Vector3(0, s * D::hip_y, D::hip_yaw_z)), Vector3::UnitZ(),
             boxLike(1.5, Vector3(0, 0, -0.04), 0.002, 0.002, 0.002));
  m.setJoint(hip_roll, at(Vector3(0, 0, D::hip_roll_z)), Vector3::UnitX(),
             boxLike(2.0, Vector3(0, 0, -0.02), 0.003, 0.003, 0.003));
  m.setJoint(hip_pitch, at(Vector3(0, 0, D::hip_pitch_z)), Vector3::UnitY(),
             boxLike(4.5, Vector3(0, 0.0, -0.15), 0.06, 0.06, 0.008));
  m.setJointLimits(hip_yaw, -0.6, 0.6, 12, 150);
  m.setJointLimits(hip_roll, -0.5, 0.5, 12, 150);
  m.setJointLimits(hip_pitch, -2.0, 0.6, 15, 150);
}
}  // namespace detail

/// Builds the reference biped Model (placements, axes, inertias, limits, names).
inline BipedModel makeBipedModel() {
  using D = BipedDimensions;
  using B = BipedBodies;
  BipedModel m;
  const BipedGeometry geo = bipedGeometry();
  for (int i = 0; i < 21; ++i) m.names[std::size_t(i)] = kBipedNames[i];

  // Pelvis + torso + arms + head: 35.8 kg, CoM 0.25 m above the pelvis origin.
  m.inertia[0] = detail::boxLike(35.8, Vector3(0, 0, 0.25), 1.56, 1.35, 0.75);
  m.lowerPositionLimit.head<7>() << -1, -1, 0.5, -1, -1, -1, -1;
  m.upperPositionLimit.head<7>() << 1, 1, 1.2, 1, 1, 1, 1;

  for (int side = 0; side < 2; ++side) {
    detail::addReferenceHip(m, side, B::hip_yaw[side], B::hip_roll[side], B::hip_pitch[side]);
    m.setJoint(B::knee[side], SE3(Matrix3::Identity(), Vector3(0, 0, -D::thigh)), Vector3::UnitY(),
               detail::boxLike(2.6, Vector3(0, 0, -0.12), 0.03, 0.03, 0.004));
    m.setJointLimits(B::knee[side], 0.0, 2.3, 15, 200);
    // The ankle: the 2RSS-1U template (placements, axes, box / slender-rod inertias, limits).
    if (side == 0) BipedAnkleL::addToModel(m, geo.ankle[side], ankleBoxInertias(geo.ankle[side]));
    else BipedAnkleR::addToModel(m, geo.ankle[side], ankleBoxInertias(geo.ankle[side]));
  }
  m.velocityLimit.head<6>().setConstant(10);
  return m;
}

/// Standing configuration: pelvis at the straight-leg standing height, everything else neutral.
inline Vec<BipedTree::NQ> bipedStandingConfiguration() {
  Vec<BipedTree::NQ> q = Vec<BipedTree::NQ>::Zero();
  q[2] = bipedGeometry().standing_height;
  q[6] = 1.0;
  for (int b : {8, 10, 18, 20}) q[BipedTree::idx_q[std::size_t(b)] + 3] = 1.0;
  return q;
}

}  // namespace spwbc::robots
