#pragma once
/// @file biped_serial.hpp
/// The serial model of the reference biped used by DMC (Fig. 3): the spanning tree without the
/// ankle mechanisms' cranks and rods, with ankle pitch and roll treated as actuated joints. The
/// cranks' and rods' masses are lumped into the shank at their neutral pose (the serial model a
/// serial WBC would use). 13 bodies, nq = 19, nv = 18.
#include "spwbc/loops/ankle_2rss1u.hpp"
#include "spwbc/robots/biped.hpp"

namespace spwbc::robots {

// clang-format off
using SerialBipedTree = Tree<
    Link<JointFreeFlyer, -1, Actuation::Unactuated>,  // 0 pelvis
    Link<JointRevolute, 0>, Link<JointRevolute, 1>, Link<JointRevolute, 2>,     // 1-3 left hip yaw, roll, pitch
    Link<JointRevolute, 3>, Link<JointRevolute, 4>, Link<JointRevolute, 5>,     // 4-6 left knee, ankle pitch, roll
    Link<JointRevolute, 0>, Link<JointRevolute, 7>, Link<JointRevolute, 8>,     // 7-9 right hip
    Link<JointRevolute, 9>, Link<JointRevolute, 10>, Link<JointRevolute, 11>>;  // 10-12 right knee, ankle
// clang-format on
using SerialBipedModel = Model<SerialBipedTree>;
using SerialBipedData = Data<SerialBipedTree>;
static_assert(SerialBipedTree::NV == 18 && SerialBipedTree::NV_ACTUATED == 12);

/// Biped body of each serial body (0..12).
inline constexpr int kSerialToBiped[13] = {0, 1, 2, 3, 4, 5, 6, 11, 12, 13, 14, 15, 16};

/// Serial (pitch, roll) torque bounds of an ankle: the box that the two motor limits allow at the
/// neutral pose, |τ_pitch| ≤ Σ_i |J_i,pitch| τ̄, |τ_roll| ≤ Σ_i |J_i,roll| τ̄ (τ = Jᵀ τ_motor).
/// This is the serial box constraint DMC enforces; it is larger than the true motor polytope,
/// which is why DMC can command motor torques beyond their limits (Sec. V-B2, Fig. 7).
inline Eigen::Matrix<Scalar, 2, 1> serialAnkleTorqueBox(const Ankle2RSS1UGeometry& g, Scalar motor_limit) {
  const Ankle2RSS1UClosedForm cf(g);
  Eigen::Matrix<Scalar, 2, 1> theta;
  Eigen::Matrix<Scalar, 2, 2> J;
  Eigen::Matrix<Scalar, 2, 1> box = Eigen::Matrix<Scalar, 2, 1>::Zero();
  if (cf.motorAngles(0, 0, theta) && cf.jacobian(0, 0, theta, J))
    box = motor_limit * J.cwiseAbs().colwise().sum().transpose();
  return box;
}

/// Builds the serial model from the full model (same placements, axes, inertias and limits for the
/// shared bodies; crank and rod inertias lumped into the shank at q = 0).
inline SerialBipedModel makeSerialBipedModel(const BipedModel& full, const Ankle2RSS1UGeometry ankle[2]) {
  SerialBipedModel m;
  for (int i = 0; i < 13; ++i) {
    const auto b = std::size_t(kSerialToBiped[i]);
    m.jointPlacement[std::size_t(i)] = full.jointPlacement[b];
    m.axis[std::size_t(i)] = full.axis[b];
    m.inertia[std::size_t(i)] = full.inertia[b];
    m.names[std::size_t(i)] = full.names[b];
  }
  m.lowerPositionLimit.head<7>() = full.lowerPositionLimit.head<7>();
  m.upperPositionLimit.head<7>() = full.upperPositionLimit.head<7>();
  m.velocityLimit.head<6>() = full.velocityLimit.head<6>();
  for (int i = 1; i < 13; ++i) {
    const auto b = std::size_t(kSerialToBiped[i]);
    const int iqf = BipedTree::idx_q[b], ivf = BipedTree::idx_v[b];
    const int iq = SerialBipedTree::idx_q[std::size_t(i)], iv = SerialBipedTree::idx_v[std::size_t(i)];
    m.lowerPositionLimit[iq] = full.lowerPositionLimit[iqf];
    m.upperPositionLimit[iq] = full.upperPositionLimit[iqf];
    m.velocityLimit[iv] = full.velocityLimit[ivf];
    m.effortLimit[iv] = full.effortLimit[ivf];
  }
  using B = BipedBodies;
  for (int s = 0; s < 2; ++s) {
    // lump crank A/B and rod A/B into the shank (their placements at q = 0)
    const int shank_s = s == 0 ? 4 : 10;
    Inertia& Y = m.inertia[std::size_t(shank_s)];
    for (int r = 0; r < 2; ++r) {
      const int motor = r == 0 ? B::motor_a[s] : B::motor_b[s];
      const int rod = r == 0 ? B::rod_a[s] : B::rod_b[s];
      const SE3 kMm = full.jointPlacement[std::size_t(motor)];
      const SE3 kMr = kMm * full.jointPlacement[std::size_t(rod)];
      Y += full.inertia[std::size_t(motor)].transformed(kMm);
      Y += full.inertia[std::size_t(rod)].transformed(kMr);
    }
    const Scalar tau_motor = full.effortLimit[BipedTree::idx_v[std::size_t(B::motor_a[s])]];
    const auto box = serialAnkleTorqueBox(ankle[s], tau_motor);
    m.effortLimit[SerialBipedTree::idx_v[std::size_t(shank_s + 1)]] = box[0];  // ankle pitch
    m.effortLimit[SerialBipedTree::idx_v[std::size_t(shank_s + 2)]] = box[1];  // ankle roll
  }
  return m;
}

/// The serial part of a full biped state.
inline void serialState(const Vec<BipedTree::NQ>& q, const Vec<BipedTree::NV>& v, Vec<SerialBipedTree::NQ>& qs,
                        Vec<SerialBipedTree::NV>& vs) {
  qs.head<7>() = q.head<7>();
  vs.head<6>() = v.head<6>();
  for (int i = 1; i < 13; ++i) {
    const auto b = std::size_t(kSerialToBiped[i]);
    qs[SerialBipedTree::idx_q[std::size_t(i)]] = q[BipedTree::idx_q[b]];
    vs[SerialBipedTree::idx_v[std::size_t(i)]] = v[BipedTree::idx_v[b]];
  }
}

}  // namespace spwbc::robots
