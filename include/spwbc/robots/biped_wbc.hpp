#pragma once
/// @file biped_wbc.hpp
/// The reference biped (robots/biped.hpp) as a whole-body-control description, and its three
/// controllers of the paper, all from the one template wbc::Wbc (wbc/controller.hpp):
///   BipedFdWbc   FD-WBC (Sovukluk et al. / Sec. IV-B), ξ = [v̇ (34), λ_l (12), λ_c]
///   BipedRdWbc   RD-WBC (Sec. IV-C), ξ = [v̇_bs (18), λ_l (12), λ_c], parallel v̇ ≡ 0
///   BipedDmc     DMC (Fig. 3): the serial WBC on the derived serial model (13 bodies, nv 18),
///                ankle pitch/roll torques mapped to the motors by the loops' mechanism Jacobian
/// Frames: the pelvis and the two sole centres (contact frames, z up); contacts: one 4-vertex
/// sole per foot, μ = 0.6; modes: DS, LS, RS, NS (wbc::BipedalModes, ids = wbc::ContactPhase);
/// stack: Table I (wbc::TableIStack).
#include "spwbc/robots/biped_loops.hpp"
#include "spwbc/wbc/contact_phase.hpp"
#include "spwbc/wbc/controller.hpp"
#include "spwbc/wbc/hold_references.hpp"

namespace spwbc::robots {

using wbc::ContactPhase;
using wbc::Formulation;
using wbc::WbcStatus;

struct BipedDescription {
  using Tree = BipedTree;
  using Loops = BipedLoops;
  using Frames = wbc::FrameList<wbc::Frame<BipedBodies::pelvis>, wbc::Frame<BipedBodies::foot[0]>,
                                wbc::Frame<BipedBodies::foot[1]>>;
  using Contacts = wbc::ContactList<wbc::PolygonContact<1, 4>, wbc::PolygonContact<2, 4>>;
  using Modes = wbc::BipedalModes;
};

/// Frame ids of the reference biped.
struct BipedFrames {
  static constexpr int pelvis = 0;
  static constexpr int sole[2] = {1, 2};  ///< left, right sole centre (contact frames)
};

/// Sole-centre frames (foot body, at the centre of the vertices, axes of the foot) and vertices.
inline wbc::RobotParameters<BipedDescription> bipedParameters() {
  const BipedGeometry g = bipedGeometry();
  wbc::RobotParameters<BipedDescription> p;
  Vector3 centre = Vector3::Zero();
  for (const auto& x : g.foot_vertices) centre += 0.25 * x;
  p.frame_name = {"pelvis", "l_sole", "r_sole"};
  for (int s = 0; s < 2; ++s) {
    const auto f = std::size_t(BipedFrames::sole[s]);
    p.frame_placement[f] = SE3(Matrix3::Identity(), centre);
    for (int i = 0; i < 4; ++i) p.vertices[std::size_t(s)][std::size_t(i)] = g.foot_vertices[i] - centre;
    p.friction[std::size_t(s)] = g.friction;
  }
  return p;
}

using BipedStack = wbc::TableIStack<BipedFrames::pelvis>;
template <Formulation F>
using BipedWbc = wbc::Wbc<BipedDescription, F, BipedStack>;
using BipedFdWbc = BipedWbc<Formulation::FD>;
using BipedRdWbc = BipedWbc<Formulation::RD>;
using BipedDmc = BipedWbc<Formulation::DMC>;
using BipedReferences = wbc::References<BipedDescription>;
using WbcOutput = wbc::WbcOutput<BipedDescription>;

}  // namespace spwbc::robots
