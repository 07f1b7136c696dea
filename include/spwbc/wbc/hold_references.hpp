#pragma once
/// @file hold_references.hpp
/// References that hold a robot still at a configuration: every frame at its pose in q, zero
/// velocities and feed-forward, the weight split evenly between the contacts of mode 0 (all
/// closed, by the convention of BipedalModes), the posture at q.
#include "spwbc/algorithms/kinematics.hpp"
#include "spwbc/wbc/references.hpp"

namespace spwbc::wbc {

template <RobotDescription D>
References<D> holdReferences(const Model<typename D::Tree>& model, Data<typename D::Tree>& data,
                             const RobotParameters<D>& params, const Vec<D::Tree::NQ>& q) {
  References<D> r;
  r.mode = 0;
  forwardKinematics(model, data, q);
  for (int f = 0; f < D::Frames::N; ++f) {
    const SE3 X = framePlacement(data, params, f);
    r.frame[std::size_t(f)].p = X.p;
    r.frame[std::size_t(f)].R = X.R;
  }
  int closed = 0;
  for (bool a : D::Modes::template At<0>::active) closed += a ? 1 : 0;
  for (int c = 0; c < D::Contacts::N; ++c)
    if (D::Modes::template At<0>::active[std::size_t(c)])
      r.wrench[std::size_t(c)] << 0, 0, 0, 0, 0, model.totalMass() * -model.gravity.z() / closed;
  r.q = q;
  return r;
}

}  // namespace spwbc::wbc
