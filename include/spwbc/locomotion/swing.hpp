#pragma once
/// @file swing.hpp
/// Swing-foot trajectory (docs/locomotion.md, eqs. S1-S3): quintic blend from the lift-off pose
/// to the touchdown target in x, y and yaw, the same blend plus a lift bump of height h in z:
///   b(s) = 10 s^3 - 15 s^4 + 6 s^5,   l(s) = 64 s^3 (1 - s)^3,   s = t / T          (S1)
///   p(t) = p0 + (p1 - p0) b(s) + h l(s) e_z,   yaw(t) = yaw0 + wrap(yaw1 - yaw0) b(s)   (S2)
/// b and l have zero first and second derivatives at s = 0 and s = 1, so position, velocity and
/// acceleration are continuous, and velocity and acceleration vanish at lift-off and touchdown;
/// max l = l(1/2) = 1, so h is the apex above the straight line. After T (a late touchdown, the
/// swing extended by the gait schedule) the target is lowered at `descent_speed`, reached through
/// a quintic velocity ramp of `descent_ramp` seconds (position, velocity, acceleration continuous):
///   dz/dt (T + tau) = -v_d b(tau / t_r)  (tau < t_r),   -v_d  (after).                     (S3)
#include "spwbc/wbc/references.hpp"

#include <cmath>
#include <numbers>

namespace spwbc::locomotion {

struct SwingSettings {
  Scalar lift_height = 0.08;   ///< h of S2 [m]
  Scalar descent_speed = 0.2;  ///< v_d of S3 [m/s]
  Scalar descent_ramp = 0.02;  ///< t_r of S3 [s]
};

/// Quintic blend b(s) of S1 and its first two derivatives with respect to s (s clamped to [0,1]).
inline void quinticBlend(Scalar s, Scalar& b, Scalar& db, Scalar& ddb) {
  s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
  const Scalar s2 = s * s, s3 = s2 * s;
  b = s3 * (10.0 - 15.0 * s + 6.0 * s2);
  db = 30.0 * s2 * (1.0 - s) * (1.0 - s);
  ddb = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s);
}
/// Lift bump l(s) = 64 s^3 (1-s)^3 of S1 and its derivatives (s clamped to [0,1]).
inline void liftBump(Scalar s, Scalar& l, Scalar& dl, Scalar& ddl) {
  s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
  const Scalar u = s * (1.0 - s);
  l = 64.0 * u * u * u;
  dl = 192.0 * u * u * (1.0 - 2.0 * s);
  ddl = 384.0 * u * (1.0 - 5.0 * s + 5.0 * s * s);
}
/// Angle wrapped to (-pi, pi].
inline Scalar wrapAngle(Scalar a) {
  constexpr Scalar pi = std::numbers::pi_v<Scalar>;
  a = std::fmod(a + pi, 2.0 * pi);
  if (a <= 0.0) a += 2.0 * pi;
  return a - pi;
}

/// One swing of one foot (S1-S3), evaluated at time t since lift-off.
struct SwingTrajectory {
  Vector3 p0 = Vector3::Zero();  ///< lift-off position (sole centre, world)
  Vector3 p1 = Vector3::Zero();  ///< touchdown target
  Scalar yaw0 = 0.0, yaw1 = 0.0;
  Scalar duration = 0.4;         ///< T [s]
  SwingSettings settings;

  /// Position, velocity and acceleration of the sole centre at time t (S2, S3).
  void evaluate(Scalar t, Vector3& p, Vector3& v, Vector3& a) const {
    const Scalar T = duration > 1e-3 ? duration : 1e-3;
    if (!(t > 0.0)) t = 0.0;  // also maps NaN to lift-off
    Scalar b, db, ddb, l, dl, ddl;
    quinticBlend(t / T, b, db, ddb);
    liftBump(t / T, l, dl, ddl);
    const Vector3 d = p1 - p0;
    const Scalar h = settings.lift_height;
    p = p0 + d * b + Vector3(0, 0, h * l);
    v = (d * db + Vector3(0, 0, h * dl)) / T;
    a = (d * ddb + Vector3(0, 0, h * ddl)) / (T * T);
    if (t > T) {  // S3: extended swing, lowering the target with a quintic velocity ramp
      const Scalar tau = t - T, vd = settings.descent_speed;
      const Scalar tr = settings.descent_ramp > 1e-6 ? settings.descent_ramp : 1e-6;
      if (tau < tr) {
        const Scalar r = tau / tr, r4 = r * r * r * r;
        Scalar bb, dbb, ddbb;
        quinticBlend(r, bb, dbb, ddbb);
        p.z() -= vd * tr * r4 * (2.5 - 3.0 * r + r * r);  // t_r times the integral of b
        v.z() -= vd * bb;
        a.z() -= vd * dbb / tr;
      } else {
        p.z() -= vd * (tau - 0.5 * tr);
        v.z() -= vd;
      }
    }
  }
  /// Yaw, yaw rate and yaw acceleration at time t (S2).
  void evaluateYaw(Scalar t, Scalar& yaw, Scalar& rate, Scalar& acc) const {
    const Scalar T = duration > 1e-3 ? duration : 1e-3;
    if (!(t > 0.0)) t = 0.0;
    Scalar b, db, ddb;
    quinticBlend(t / T, b, db, ddb);
    const Scalar dy = wrapAngle(yaw1 - yaw0);
    yaw = yaw0 + dy * b;
    rate = dy * db / T;
    acc = dy * ddb / (T * T);
  }
  /// Frame reference of the swing foot (sole centre, LocalWorldAligned) at time t.
  wbc::FrameReference reference(Scalar t) const {
    wbc::FrameReference r;
    Vector3 v, a;
    evaluate(t, r.p, v, a);
    Scalar yaw, rate, acc;
    evaluateYaw(t, yaw, rate, acc);
    r.R = rotZ(yaw);
    r.twist << 0, 0, rate, v;
    r.accel << 0, 0, acc, a;
    return r;
  }
};

}  // namespace spwbc::locomotion
