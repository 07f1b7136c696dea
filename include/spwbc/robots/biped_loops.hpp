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
#include <type_traits>

#include "spwbc/algorithms/jacobian.hpp"
#include "spwbc/loops/loops.hpp"
#include "spwbc/robots/biped.hpp"

namespace spwbc::robots {

using BipedAnkleL = Ankle2RSS1U<BipedBodies::knee[0], BipedBodies::ankle_pitch[0]>;
using BipedAnkleR = Ankle2RSS1U<BipedBodies::knee[1], BipedBodies::ankle_pitch[1]>;
using BipedLoops = MakeLoopSet_t<BipedTree, BipedAnkleL::Closures, BipedAnkleR::Closures>;
using BipedLoopModel = LoopModel<BipedLoops>;
using BipedLoopData = LoopData<BipedLoops>;

namespace detail {
template <class Mech, int First, std::size_t... I>
constexpr bool sameLinks(std::index_sequence<I...>) {
  return (std::is_same_v<typename BipedTree::template LinkAt<First + int(I)>, std::tuple_element_t<I, typename Mech::Links>> && ...);
}
}  // namespace detail
static_assert(detail::sameLinks<BipedAnkleL, BipedBodies::ankle_pitch[0]>(std::make_index_sequence<6>{}),
              "the biped's left ankle bodies must be the 2RSS-1U template's links");
static_assert(detail::sameLinks<BipedAnkleR, BipedBodies::ankle_pitch[1]>(std::make_index_sequence<6>{}),
              "the biped's right ankle bodies must be the 2RSS-1U template's links");
static_assert(BipedLoops::NC == 12 && BipedLoops::NL == 4);
static_assert(BipedLoops::NV_FORWARD == 16 && BipedLoops::NV_INVERSE == 16);

/// The biped's ankle geometry of one side as template parameters (limits from the model).
inline Ankle2RSS1UGeometry bipedAnkleGeometry(int side, const BipedModel& model) {
  const AnkleGeometry a = bipedGeometry().ankle[side];
  Ankle2RSS1UGeometry g;
  g.ujoint = a.ujoint;
  for (int i = 0; i < 2; ++i) {
    g.crank_pivot[i] = a.crank_pivot[i];
    g.crank_axis[i] = Vector3::UnitY();
    g.crank_zero_dir[i] = -Vector3::UnitX();
    g.crank_length[i] = a.crank_length[i];
    g.rod_length[i] = a.rod_length[i];
    g.foot_attach[i] = a.foot_attach[i];
  }
  const int iqp = BipedTree::idx_q[std::size_t(BipedBodies::ankle_pitch[side])];
  const int iqr = BipedTree::idx_q[std::size_t(BipedBodies::ankle_roll[side])];
  const int iqm = BipedTree::idx_q[std::size_t(BipedBodies::motor_a[side])];
  g.pitch_limits[0] = model.lowerPositionLimit[iqp];
  g.pitch_limits[1] = model.upperPositionLimit[iqp];
  g.roll_limits[0] = model.lowerPositionLimit[iqr];
  g.roll_limits[1] = model.upperPositionLimit[iqr];
  g.motor_limits[0] = model.lowerPositionLimit[iqm];
  g.motor_limits[1] = model.upperPositionLimit[iqm];
  return g;
}

/// Loop model of the reference biped: closure frames of the four ankle loops, structural ranks
/// measured at the standing configuration.
inline BipedLoopModel makeBipedLoopModel(const BipedModel& model) {
  BipedLoopModel lm;
  BipedAnkleL::addToLoopModel(lm, 0, bipedAnkleGeometry(0, model), "l_rod_a", "l_rod_b");
  BipedAnkleR::addToLoopModel(lm, 2, bipedAnkleGeometry(1, model), "r_rod_a", "r_rod_b");
  static BipedData data;  // one-off workspace (not a stack temporary: a few tens of kB)
  BipedLoopData ld;
  initializeLoopModel(model, data, lm, ld, bipedStandingConfiguration());
  return lm;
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
