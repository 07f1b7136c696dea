#pragma once
/// @file wbc_interface.hpp
/// The locomotion layer ↔ whole-body controller of a two-footed robot description D (Fig. 5):
///   measureLocomotion  the planner's input from the controller's state: body pose and velocity,
///                      sole centres and yaws from forward kinematics of q (free-flyer root, v in
///                      body axes: docs/conventions.md)
///   writeReferences    the planner's output into wbc::References<D>: mode = contact phase
///                      (wbc::BipedalModes ids), the body frame reference (eq. 18), the sole
///                      frames' references (swing task) and the contact wrenches f^mpc (eq. 19)
/// D's contacts 0 and 1 are the left and right soles (as in robots/biped_wbc.hpp and
/// robots/humanoid_wbc.hpp), its modes wbc::BipedalModes.
#include <type_traits>

#include "spwbc/model/data.hpp"
#include "spwbc/model/joints.hpp"
#include "spwbc/spatial/so3.hpp"
#include "spwbc/wbc/contact_phase.hpp"
#include "spwbc/wbc/description.hpp"
#include "spwbc/wbc/references.hpp"

namespace spwbc::locomotion {

/// What LocomotionPlanner::update writes in one tick (the members it fills in any references struct).
struct PlannerReferences {
  wbc::ContactPhase phase = wbc::ContactPhase::DS;
  wbc::FrameReference body;     ///< body (root) frame, eq. 18
  wbc::FrameReference foot[2];  ///< sole centres: the swing reference, or the stance pose at rest
  Force wrench[2] = {Force::Zero(), Force::Zero()};  ///< [n; f] about the sole centre, world axes (eq. 19)
};

namespace detail {
template <class D>
constexpr bool twoSoleDescription() {
  return D::Contacts::N == 2 && std::is_same_v<typename D::Modes, wbc::BipedalModes> &&
         D::Tree::kinds[0] == JointKind::FreeFlyer;
}
}  // namespace detail

/// Fills the planner's measurement from the controller's state (q, v): `data` must hold the
/// forward kinematics of q (oMi). The body is the root (free-flyer) body; contact flags are left
/// to the caller (m.contact, m.contact_valid).
template <class D, class Measurement>
void measureLocomotion(const Data<typename D::Tree>& data, const wbc::RobotParameters<D>& params,
                       const Vec<D::Tree::NV>& v, Measurement& m) {
  static_assert(detail::twoSoleDescription<D>(),
                "measureLocomotion: D needs two sole contacts (0 left, 1 right), wbc::BipedalModes and a "
                "free-flyer root");
  const SE3& oMb = data.oMi[0];
  m.R = oMb.R;
  m.p = oMb.p;
  m.omega = oMb.R * v.template head<3>();
  m.pdot = oMb.R * v.template segment<3>(3);
  for (int s = 0; s < 2; ++s) {
    const SE3 oMf = wbc::framePlacement(data, params, D::Contacts::frame[std::size_t(s)]);
    m.sole[s] = oMf.p;
    m.sole_yaw[s] = yawOf(oMf.R);
  }
}

/// Writes one tick of planner output into the controller's references: mode, the frame
/// `body_frame`, the two sole frames and their wrenches. Other members of `out` are untouched.
template <class D>
void writeReferences(const PlannerReferences& in, int body_frame, wbc::References<D>& out) {
  static_assert(detail::twoSoleDescription<D>(),
                "writeReferences: D needs two sole contacts (0 left, 1 right) and wbc::BipedalModes");
  out.mode = int(in.phase);
  out.frame[std::size_t(body_frame)] = in.body;
  for (int s = 0; s < 2; ++s) {
    out.frame[std::size_t(D::Contacts::frame[std::size_t(s)])] = in.foot[s];
    out.wrench[std::size_t(s)] = in.wrench[s];
  }
}

}  // namespace spwbc::locomotion
