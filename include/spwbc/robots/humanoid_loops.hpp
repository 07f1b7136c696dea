#pragma once
/// @file humanoid_loops.hpp
/// The six loops of the humanoid (robots/humanoid.hpp), in this order:
///   l_knee  RevoluteClosure<l_knee_coupler, l_knee>  rows 0-4   (2 rotational, 3 translational)
///   l_rod_a SphericalClosure<l_rod_a, l_ankle_roll>  rows 5-7
///   l_rod_b SphericalClosure<l_rod_b, l_ankle_roll>  rows 8-10
///   r_knee, r_rod_a, r_rod_b                          rows 11-15, 16-18, 19-21
/// NC = 22. The parallelogram is planar: of its 5 rows only 2 are independent, so the structural
/// rank of the loop Jacobian's unknown blocks is 2·(2 + 6) = 16 (LoopModel::rank_forward /
/// rank_inverse, measured by initializeLoopModel and used by the solvers of loops/solvers.hpp).
///
///   const auto model = makeHumanoidModel();
///   HumanoidData data;  HumanoidLoopData ld;                     // workspaces, owned by the caller
///   const auto loops = makeHumanoidLoopModel(model, data, ld);
///   Vec<HumanoidTree::NQ> q;
///   humanoidStandingConfiguration(model, loops, data, ld, q);   // bent knees, soles flat on z = 0
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/loops/loops.hpp"
#include "spwbc/robots/humanoid.hpp"

namespace spwbc::robots {

using HumanoidLoops = MakeLoopSet_t<HumanoidTree, HumanoidLegL::Closures, HumanoidLegR::Closures>;
using HumanoidLoopModel = LoopModel<HumanoidLoops>;
using HumanoidLoopData = LoopData<HumanoidLoops>;

static_assert(HumanoidLoops::NL == 6 && HumanoidLoops::NC == 22);
/// Forward unknowns per leg: knee, coupler, ankle pitch, roll, 2 rods (3 each); inverse unknowns:
/// knee motor, coupler, 2 ankle motors, 2 rods.
static_assert(HumanoidLoops::NV_FORWARD == 20 && HumanoidLoops::NV_INVERSE == 20);
inline constexpr int kHumanoidLoopRank = 16;  ///< structural rank of the 22 loop rows

/// Loop model of the humanoid: the closure frames of the six loops and their structural ranks,
/// measured at the neutral configuration (closed by construction). data / ld are workspaces.
inline HumanoidLoopModel makeHumanoidLoopModel(const HumanoidModel& model, HumanoidData& data, HumanoidLoopData& ld) {
  HumanoidLoopModel lm;
  const HumanoidGeometry g = humanoidGeometry();
  HumanoidLegL::Knee::addToLoopModel(lm, 0, g.knee[0], "l_knee");
  HumanoidLegL::Ankle::addToLoopModel(lm, 1, g.ankle[0], "l_rod_a", "l_rod_b");
  HumanoidLegR::Knee::addToLoopModel(lm, 3, g.knee[1], "r_knee");
  HumanoidLegR::Ankle::addToLoopModel(lm, 4, g.ankle[1], "r_rod_a", "r_rod_b");
  initializeLoopModel(model, data, lm, ld, humanoidNeutralConfiguration());
  return lm;
}
/// The same with workspaces on the stack (about 40 kB; start-up code only).
inline HumanoidLoopModel makeHumanoidLoopModel(const HumanoidModel& model) {
  HumanoidData data;
  HumanoidLoopData ld;
  return makeHumanoidLoopModel(model, data, ld);
}

/// Serial posture of the bent-knee stance.
struct HumanoidStance {
  Scalar hip_flexion = 0.3;      ///< a: hip pitch -a, knee 2a, ankle pitch -a (soles parallel to the pelvis)
  Scalar shoulder_roll = 0.15;   ///< arms out (left +, right -)
  Scalar elbow = -0.4;           ///< forearms forward
};

/// Closed bent-knee standing configuration: serial joints from `stance`, the parallel coordinates
/// (knee motors and couplers, ankle motors and rods) from the inverse position solver (SPIK,
/// eq. 7), pelvis lowered so that both soles lie flat on z = 0. q is written only on success.
inline LoopSolverResult humanoidStandingConfiguration(const HumanoidModel& model, const HumanoidLoopModel& loops,
                                                      HumanoidData& data, HumanoidLoopData& ld,
                                                      Vec<HumanoidTree::NQ>& q, const HumanoidStance& stance = {},
                                                      const LoopSolverOptions& opt = {}) {
  using B = HumanoidBodies;
  auto iq = [](int body) { return HumanoidTree::idx_q[std::size_t(body)]; };
  Vec<HumanoidTree::NQ> qt = humanoidNeutralConfiguration();
  const Scalar a = stance.hip_flexion;
  for (int s = 0; s < 2; ++s) {
    qt[iq(B::hip_pitch[s])] = -a;
    qt[iq(B::knee[s])] = 2 * a;
    qt[iq(B::ankle_pitch[s])] = -a;
    qt[iq(B::knee_motor[s])] = 2 * a;     // warm start: the parallelogram's unit transmission
    qt[iq(B::knee_coupler[s])] = -2 * a;
    qt[iq(B::shoulder_roll[s])] = s == 0 ? stance.shoulder_roll : -stance.shoulder_roll;
    qt[iq(B::elbow[s])] = stance.elbow;
  }
  const LoopSolverResult r = solveInversePosition(model, data, loops, ld, qt, opt);
  if (!r.ok()) return r;
  forwardKinematics(model, data, qt);
  qt[2] -= data.oMi[std::size_t(B::foot[0])].p.z() - humanoidGeometry().sole_height;  // soles on z = 0
  q = qt;
  return r;
}

}  // namespace spwbc::robots
