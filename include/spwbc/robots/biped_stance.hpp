#pragma once
/// @file biped_stance.hpp
/// A bent-knee stance of the reference biped with the loops closed: the straight-leg neutral pose
/// is a kinematic singularity of the legs (the foot constraint loses rank), so controllers and
/// experiments start from this one. Feet flat on the ground (z = 0), hip pitch = -a, knee = 2a,
/// ankle pitch = -a; motor angles and rod orientations from SPIK (Sec. II-C).
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/robots/biped_loops.hpp"

namespace spwbc::robots {

/// Closed bent-knee stance (a: hip flexion [rad]); returns false if SPIK fails (q untouched then).
/// data / ld are workspaces.
inline bool bipedCrouchedConfiguration(const BipedModel& model, const BipedLoopModel& loops, BipedData& data,
                                       BipedLoopData& ld, Vec<BipedTree::NQ>& q, Scalar a = 0.3) {
  Vec<BipedTree::NQ> qt = bipedStandingConfiguration();
  for (int s = 0; s < 2; ++s) {
    qt[BipedTree::idx_q[std::size_t(BipedBodies::hip_pitch[s])]] = -a;
    qt[BipedTree::idx_q[std::size_t(BipedBodies::knee[s])]] = 2 * a;
  }
  const Scalar pitch[2] = {-a, -a}, roll[2] = {0, 0};
  if (!solveBipedAnkleIK(model, data, loops, ld, qt, pitch, roll).ok()) return false;
  forwardKinematics(model, data, qt);
  const Scalar sole = bipedGeometry().sole_height;
  qt[2] -= data.oMi[std::size_t(BipedBodies::foot[0])].p.z() - sole;  // feet on the ground
  q = qt;
  return true;
}
/// The same with workspaces on the stack (about 25 kB; start-up code only).
inline bool bipedCrouchedConfiguration(const BipedModel& model, const BipedLoopModel& loops, Vec<BipedTree::NQ>& q,
                                       Scalar a = 0.3) {
  BipedData data;
  BipedLoopData ld;
  return bipedCrouchedConfiguration(model, loops, data, ld, q, a);
}

}  // namespace spwbc::robots
