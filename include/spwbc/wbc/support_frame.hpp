#pragma once
/// @file support_frame.hpp
/// The support frame of a stance and references anchored to it.
///
/// Support frame S of a set of closed contacts: origin at the mean of their contact-frame origins,
/// z along world z, x along their mean heading (the mean of the frames' x axes projected on the
/// ground plane). A standing reference held fixed in the world drifts away from the feet whenever
/// the feet move (soft-contact creep in a simulator, slip on a real floor) or the estimator's base
/// position drifts (it is unobservable from IMU + leg kinematics, docs/estimation.md); the legs then
/// lean into the error with tangential foot forces, which make the feet creep further. A reference
/// expressed in S keeps its pose relative to the feet instead: StanceAnchor captures a frame's pose
/// in S once and returns it in the world at every tick.
#include <array>

#include "spwbc/model/data.hpp"
#include "spwbc/wbc/description.hpp"
#include "spwbc/wbc/references.hpp"

namespace spwbc::wbc {

/// S of the contacts with closed[c] = true; data holds forward kinematics of the current q.
/// With no closed contact, or with headings that cancel, returns false and leaves S untouched.
template <RobotDescription D>
bool supportFrame(const Data<typename D::Tree>& data, const RobotParameters<D>& params,
                  const std::array<bool, std::size_t(D::Contacts::N)>& closed, SE3& S) {
  Vector3 p = Vector3::Zero(), heading = Vector3::Zero();
  int n = 0;
  for (int c = 0; c < D::Contacts::N; ++c) {
    if (!closed[std::size_t(c)]) continue;
    const int f = D::Contacts::frame[std::size_t(c)];
    const SE3 X = framePlacement(data, params, f);
    p += X.p;
    heading += Vector3(X.R(0, 0), X.R(1, 0), 0);
    ++n;
  }
  if (n == 0 || !(heading.norm() > 1e-9) || !p.allFinite()) return false;
  S = SE3(rotZ(std::atan2(heading.y(), heading.x())), p / n);
  return true;
}

/// A frame reference held fixed in the support frame (quiet standing over moving feet).
template <RobotDescription D>
class StanceAnchor {
 public:
  static constexpr int NCT = D::Contacts::N;
  using Closed = std::array<bool, std::size_t(NCT)>;

  /// Captures the pose `X_world` of a frame relative to the support of `closed` (data: forward
  /// kinematics of the pose the stance is measured at). False if that support is undefined.
  bool capture(const Data<typename D::Tree>& data, const RobotParameters<D>& params, const Closed& closed,
               const SE3& X_world) {
    SE3 S;
    if (!supportFrame<D>(data, params, closed, S)) return false;
    closed_ = closed;
    offset_ = S.inverse() * X_world;
    valid_ = true;
    return true;
  }
  /// Writes the captured pose, seen from the support of the current kinematics (data), into
  /// ref.R / ref.p; twist and feed-forward are left to the caller. False (ref untouched) before a
  /// capture or when the support is undefined.
  bool apply(const Data<typename D::Tree>& data, const RobotParameters<D>& params, FrameReference& ref) const {
    SE3 S;
    if (!valid_ || !supportFrame<D>(data, params, closed_, S)) return false;
    const SE3 X = S * offset_;
    ref.R = X.R;
    ref.p = X.p;
    return true;
  }
  /// The captured pose in S.
  const SE3& offset() const { return offset_; }

 private:
  Closed closed_{};
  SE3 offset_ = SE3::Identity();
  bool valid_ = false;
};

}  // namespace spwbc::wbc
