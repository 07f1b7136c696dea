#pragma once
/// @file kinematics_inputs.hpp
/// The model quantities one WBC tick needs, computed once per tick by a robot adapter (e.g.
/// robots/biped_wbc.hpp) and read by the task builders (tasks.hpp). Jacobians are
/// ReferenceFrame::LocalWorldAligned ([ω; ṗ] rows), bias terms J̇v in the same frame.
#include <array>

#include "spwbc/config.hpp"
#include "spwbc/spatial.hpp"

namespace spwbc::wbc {

template <int NV_, int NC_, int NFEET_ = 2, int NVERT_ = 4>
struct WbcKinematics {
  static constexpr int NV = NV_, NC = NC_, NFEET = NFEET_, NVERT = NVERT_;
  Mat<NV, NV> H = Mat<NV, NV>::Zero();   ///< joint-space inertia (eq. 9)
  Vec<NV> nle = Vec<NV>::Zero();         ///< C + g (eq. 9)
  Mat<NC, NV> Jl = Mat<NC, NV>::Zero();  ///< loop Jacobian J_l (eq. 3)
  Vec<NC> gamma = Vec<NC>::Zero();       ///< J_l v̇ = γ (eq. 6); only computed when needed (FD)
  // floating body (pelvis)
  SE3 body;
  Motion body_twist = Motion::Zero();    ///< [ω; ṗ] world
  Mat<6, NV> Jbody = Mat<6, NV>::Zero();
  Motion dJv_body = Motion::Zero();
  // feet (frame at the ankle centre, on the foot body)
  std::array<SE3, NFEET> foot{};
  std::array<Motion, NFEET> foot_twist{};
  std::array<Mat<6, NV>, NFEET> Jfoot{};
  std::array<Motion, NFEET> dJv_foot{};
  // sole vertices: world positions and point Jacobians (eq. 15), sole centre (anchor of eq. 19)
  std::array<std::array<Vector3, NVERT>, NFEET> pvert{};
  std::array<std::array<Mat<3, NV>, NVERT>, NFEET> Jvert{};
  std::array<Vector3, NFEET> sole_center{};
};

}  // namespace spwbc::wbc
