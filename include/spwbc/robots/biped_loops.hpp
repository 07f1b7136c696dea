#pragma once
/// @file biped_loops.hpp
/// The four ankle loops of the reference biped (robots/biped.hpp), closed with the 2RSS-1U ankle
/// template: per side, SphericalClosure<rod_a, foot> and SphericalClosure<rod_b, foot>;
/// NC = 12 rows, ordered l_rod_a (rows 0-2), l_rod_b (3-5), r_rod_a (6-8), r_rod_b (9-11).
/// Rows are world-aligned: φ = p_foot_attach - p_rod_end, J_l v = its time derivative,
/// J_l v̇ = γ (loops/constraints.hpp).
///
/// The knee's parallelogram (loop L_1 of Fig. 2) is collapsed to the actuated knee joint (see
/// loops/parallelogram_knee.hpp), so it contributes no loop rows here.
///
///   const auto model = makeBipedModel();
///   auto loops = makeBipedLoopModel(model);        // closure frames + structural ranks
///   LoopData<BipedLoops> ld;
///   computeJointJacobians(model, data, q);  computeLoopJacobian(model, data, loops, ld);   // ld.J
///   computeBiasAccelerations(model, data, q, v);  computeLoopBias(model, data, loops, ld);  // ld.gamma
///   solveBipedAnkleIK(model, data, loops, ld, q, pitch, roll);   // SPIK: motor angles
#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/loops/loops.hpp"
#include "spwbc/robots/biped.hpp"

namespace spwbc::robots {

using BipedLoops = MakeLoopSet_t<BipedTree, BipedAnkleL::Closures, BipedAnkleR::Closures>;
using BipedLoopModel = LoopModel<BipedLoops>;
using BipedLoopData = LoopData<BipedLoops>;

static_assert(BipedAnkleL::pitch == BipedBodies::ankle_pitch[0] && BipedAnkleR::rod[1] == BipedBodies::rod_b[1],
              "the biped's ankle bodies are the 2RSS-1U template's");
static_assert(BipedLoops::NC == 12 && BipedLoops::NL == 4);
static_assert(BipedLoops::NV_FORWARD == 16 && BipedLoops::NV_INVERSE == 16);

/// The biped's ankle geometry of one side (bipedGeometry().ankle[side]) with the limits of `model`.
inline Ankle2RSS1UGeometry bipedAnkleGeometry(int side, const BipedModel& model) {
  Ankle2RSS1UGeometry g = bipedGeometry().ankle[side];
  const int iqp = BipedTree::idx_q[std::size_t(BipedBodies::ankle_pitch[side])];
  const int iqr = BipedTree::idx_q[std::size_t(BipedBodies::ankle_roll[side])];
  g.pitch_limits[0] = model.lowerPositionLimit[iqp];
  g.pitch_limits[1] = model.upperPositionLimit[iqp];
  g.roll_limits[0] = model.lowerPositionLimit[iqr];
  g.roll_limits[1] = model.upperPositionLimit[iqr];
  for (int i = 0; i < 2; ++i) {
    const int b = i == 0 ? BipedBodies::motor_a[side] : BipedBodies::motor_b[side];
    const int iqm = BipedTree::idx_q[std::size_t(b)], ivm = BipedTree::idx_v[std::size_t(b)];
    g.motor_limits[i][0] = model.lowerPositionLimit[iqm];
    g.motor_limits[i][1] = model.upperPositionLimit[iqm];
    g.motor_velocity[i] = model.velocityLimit[ivm];
    g.motor_effort[i] = model.effortLimit[ivm];
  }
  return g;
}

/// Loop model of the reference biped: closure frames of the four ankle loops, structural ranks
/// measured at the standing configuration. data / ld are workspaces.
inline BipedLoopModel makeBipedLoopModel(const BipedModel& model, BipedData& data, BipedLoopData& ld) {
  BipedLoopModel lm;
  BipedAnkleL::addToLoopModel(lm, 0, bipedAnkleGeometry(0, model), "l_rod_a", "l_rod_b");
  BipedAnkleR::addToLoopModel(lm, 2, bipedAnkleGeometry(1, model), "r_rod_a", "r_rod_b");
  initializeLoopModel(model, data, lm, ld, bipedStandingConfiguration());
  return lm;
}
/// The same with workspaces on the stack (about 25 kB; start-up code only).
inline BipedLoopModel makeBipedLoopModel(const BipedModel& model) {
  BipedData data;
  BipedLoopData ld;
  return makeBipedLoopModel(model, data, ld);
}

/// q / v indices of the ankle joints of side s (0 left, 1 right).
struct BipedAnkleIndex {
  static constexpr int q_pitch(int s) { return BipedTree::idx_q[std::size_t(BipedBodies::ankle_pitch[s])]; }
  static constexpr int q_roll(int s) { return BipedTree::idx_q[std::size_t(BipedBodies::ankle_roll[s])]; }
  static constexpr int q_motor_a(int s) { return BipedTree::idx_q[std::size_t(BipedBodies::motor_a[s])]; }
  static constexpr int q_motor_b(int s) { return BipedTree::idx_q[std::size_t(BipedBodies::motor_b[s])]; }
  static constexpr int v_pitch(int s) { return BipedTree::idx_v[std::size_t(BipedBodies::ankle_pitch[s])]; }
  static constexpr int v_roll(int s) { return BipedTree::idx_v[std::size_t(BipedBodies::ankle_roll[s])]; }
  static constexpr int v_motor_a(int s) { return BipedTree::idx_v[std::size_t(BipedBodies::motor_a[s])]; }
  static constexpr int v_motor_b(int s) { return BipedTree::idx_v[std::size_t(BipedBodies::motor_b[s])]; }
};

/// SPIK (Fig. 5) for both ankles: sets the pitch/roll targets (index 0 left, 1 right) and solves
/// the motor angles and rod orientations, warm-started from q. On Success q holds the targets and
/// the new motor/rod coordinates; on failure q is unchanged.
inline LoopSolverResult solveBipedAnkleIK(const BipedModel& model, BipedData& data, const BipedLoopModel& lm,
                                          BipedLoopData& ld, Vec<BipedTree::NQ>& q, const Scalar pitch[2],
                                          const Scalar roll[2], const LoopSolverOptions& opt = {}) {
  Vec<BipedTree::NQ> qt = q;
  for (int s = 0; s < 2; ++s) {
    qt[BipedAnkleIndex::q_pitch(s)] = pitch[s];
    qt[BipedAnkleIndex::q_roll(s)] = roll[s];
  }
  const LoopSolverResult r = solveInversePosition(model, data, lm, ld, qt, opt);
  if (r.ok()) q = qt;
  return r;
}

/// SPIK at the velocity level: motor (and rod) rates for pitch/roll rates, at a closed q.
inline LoopSolverResult solveBipedAnkleIKVelocity(const BipedModel& model, BipedData& data, const BipedLoopModel& lm,
                                                  BipedLoopData& ld, const Vec<BipedTree::NQ>& q,
                                                  Vec<BipedTree::NV>& v, const Scalar pitch_rate[2],
                                                  const Scalar roll_rate[2], const LoopSolverOptions& opt = {}) {
  Vec<BipedTree::NV> vt = v;
  for (int s = 0; s < 2; ++s) {
    vt[BipedAnkleIndex::v_pitch(s)] = pitch_rate[s];
    vt[BipedAnkleIndex::v_roll(s)] = roll_rate[s];
  }
  const LoopSolverResult r = solveInverseVelocity(model, data, lm, ld, q, vt, opt);
  if (r.ok()) v = vt;
  return r;
}

}  // namespace spwbc::robots
