#pragma once
/// @file footstep.hpp
/// Footstep placement (docs/locomotion.md, eqs. F1-F3): Raibert's rule with a capture-point
/// feedback gain, for a commanded planar velocity v_cmd (body-yaw axes) and yaw rate w_cmd.
/// With t_td the time to touchdown and T_st the stance duration that follows it,
///   yaw_td = yaw + w_cmd t_td,   p_td = c + Rz(yaw + w_cmd t_td / 2) v_cmd t_td           (F1)
///   p_f = p_td + Rz(yaw_td) o_side + T_st/2 v_w + k sqrt(h/g) (v - v_w) + 1/2 (h/g) v_w x w_cmd e_z
///                                                                                       (F2)
/// (v_w = Rz(yaw_td) v_cmd; v the measured horizontal CoM velocity; o_side the nominal foot
/// offset; sqrt(h/g) the capture-point time constant of the LIP of height h), and the offset of
/// p_f from p_td is clamped, in the body-yaw axes at touchdown, to a kinematic box per foot (F3).
/// The foothold height is the ground height; the foot yaw at touchdown is yaw_td.
#include "spwbc/locomotion/swing.hpp"

namespace spwbc::locomotion {

struct FootstepSettings {
  Vector3 nominal_offset[2] = {Vector3(0, 0.10, 0), Vector3(0, -0.10, 0)};  ///< o_side, body-yaw axes
  Vector3 box_min[2] = {Vector3(-0.40, 0.05, 0), Vector3(-0.40, -0.30, 0)};  ///< F3 box, body-yaw axes
  Vector3 box_max[2] = {Vector3(0.40, 0.30, 0), Vector3(0.40, -0.05, 0)};
  Scalar feedback_gain = 1.0;      ///< k of F2
  Scalar centrifugal_gain = 1.0;   ///< scales the 1/2 (h/g) v x w term of F2
  Scalar gravity = 9.81;
  Scalar ground_height = 0.0;
};

/// State and command the rule needs.
struct FootstepInput {
  Vector3 com = Vector3::Zero();      ///< c, world
  Vector3 com_vel = Vector3::Zero();  ///< v, world (its z is ignored)
  Scalar yaw = 0.0;                   ///< body yaw
  Scalar height = 0.9;                ///< h, CoM height above the ground
  Vector3 v_cmd = Vector3::Zero();    ///< commanded velocity, body-yaw axes (z ignored)
  Scalar yaw_rate_cmd = 0.0;          ///< w_cmd
};

struct Foothold {
  Vector3 p = Vector3::Zero();  ///< sole centre at touchdown, world
  Scalar yaw = 0.0;
  bool clamped = false;         ///< the F3 box was active
};

/// Foothold of foot `side` touching down in t_td seconds for a stance of t_stance seconds (F1-F3).
inline Foothold planFoothold(int side, const FootstepInput& in, Scalar t_td, Scalar t_stance, const FootstepSettings& s) {
  const auto sd = std::size_t(side != 0);
  if (!(t_td >= 0.0) || !std::isfinite(t_td)) t_td = 0.0;
  if (!(t_stance >= 0.0) || !std::isfinite(t_stance)) t_stance = 0.0;
  Vector3 vc(in.v_cmd.x(), in.v_cmd.y(), 0.0);
  const Scalar yaw_td = in.yaw + in.yaw_rate_cmd * t_td;
  const Vector3 p_td = in.com + rotZ(in.yaw + 0.5 * in.yaw_rate_cmd * t_td) * vc * t_td;  // F1
  const Matrix3 Rtd = rotZ(yaw_td);
  const Vector3 vw = Rtd * vc;
  const Vector3 v(in.com_vel.x(), in.com_vel.y(), 0.0);
  const Scalar h = in.height > 0.0 ? in.height : 0.0;
  Vector3 off = Rtd * s.nominal_offset[sd] + 0.5 * t_stance * vw +
                s.feedback_gain * std::sqrt(h / s.gravity) * (v - vw) +
                s.centrifugal_gain * 0.5 * (h / s.gravity) * vw.cross(Vector3(0, 0, in.yaw_rate_cmd));  // F2
  Vector3 ob = Rtd.transpose() * off;  // F3: clamp in the body-yaw axes at touchdown
  Foothold f;
  for (int i = 0; i < 2; ++i) {
    const Scalar lo = s.box_min[sd][i], hi = s.box_max[sd][i];
    const Scalar c = ob[i] < lo ? lo : (ob[i] > hi ? hi : ob[i]);
    f.clamped = f.clamped || c != ob[i];
    ob[i] = c;
  }
  ob.z() = 0.0;
  f.p = p_td + Rtd * ob;
  f.p.z() = s.ground_height;
  f.yaw = yaw_td;
  if (!f.p.allFinite() || !std::isfinite(f.yaw)) {  // bad input: the nominal offset under the CoM
    f.p = (in.com.allFinite() ? in.com : Vector3::Zero()) + s.nominal_offset[sd];
    f.p.z() = s.ground_height;
    f.yaw = std::isfinite(in.yaw) ? in.yaw : 0.0;
    f.clamped = true;
  }
  return f;
}

}  // namespace spwbc::locomotion
