#pragma once
/// @file so3.hpp
/// Exponential and logarithm maps of SO(3) (Rodrigues), and the quaternion versions.
#include <algorithm>
#include <cmath>

#include "spwbc/spatial/skew.hpp"

namespace spwbc {

/// exp: so(3) -> SO(3), R = I + sin|w|/|w| [w]x + (1-cos|w|)/|w|² [w]x², with Taylor terms near 0.
inline Matrix3 exp3(const Vector3& w) {
  const Scalar t2 = w.squaredNorm();
  Scalar a, b;
  if (t2 < 1e-8) {
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
  } else {
    const Scalar t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  Matrix3 R = b * (w * w.transpose());
  R.diagonal().array() += 1.0 - b * t2;
  R(0, 1) -= a * w.z(); R(1, 0) += a * w.z();
  R(0, 2) += a * w.y(); R(2, 0) -= a * w.y();
  R(1, 2) -= a * w.x(); R(2, 1) += a * w.x();
  return R;
}

/// log: SO(3) -> so(3) (the rotation vector, |w| <= pi). Robust near the identity and near pi.
inline Vector3 log3(const Matrix3& R) {
  const Scalar c = std::clamp((R.trace() - 1.0) * 0.5, Scalar(-1), Scalar(1));
  const Vector3 s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(t) axis
  if (c > 1.0 - 1e-6) {
    // t small: t/sin t ~ 1 + t²/6, sin t ~ |s|/2.
    const Scalar st2 = 0.25 * s.squaredNorm();
    return 0.5 * (1.0 + st2 / 6.0) * s;
  }
  const Scalar t = std::acos(c);
  if (c > -0.99) return (0.5 * t / std::sin(t)) * s;
  // Near pi: axis from the diagonal of R = cos t I + (1-cos t) a aᵀ + sin t [a]x.
  Vector3 a;
  const Scalar k = 1.0 / (1.0 - c);
  int i = 0;
  R.diagonal().maxCoeff(&i);
  a[i] = std::sqrt(std::max(Scalar(0), (R(i, i) - c) * k));
  const int j = (i + 1) % 3, l = (i + 2) % 3;
  a[j] = (R(i, j) + R(j, i)) * 0.5 * k / a[i];
  a[l] = (R(i, l) + R(l, i)) * 0.5 * k / a[i];
  a.normalize();
  if (a.dot(s) < 0) a = -a;  // sign from the antisymmetric part
  return t * a;
}

/// Quaternion exponential: the unit quaternion of rotation vector w.
inline Quaternion quatExp(const Vector3& w) {
  const Scalar t = w.norm();
  const Scalar h = 0.5 * t;
  const Scalar sc = (t < 1e-6) ? 0.5 - t * t / 48.0 : std::sin(h) / t;  // sin(t/2)/t
  return Quaternion(std::cos(h), sc * w.x(), sc * w.y(), sc * w.z());
}

/// Quaternion logarithm (rotation vector, |w| <= pi), sign-invariant in q.
inline Vector3 quatLog(const Quaternion& q_in) {
  Quaternion q = q_in;
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vector3 v = q.vec();
  const Scalar s = v.norm();
  const Scalar t = 2.0 * std::atan2(s, q.w());
  const Scalar k = (s < 1e-9) ? 2.0 / q.w() : t / s;
  return k * v;
}

/// Rotation about world z by yaw ψ.
inline Matrix3 rotZ(Scalar yaw) {
  Matrix3 R;
  const Scalar c = std::cos(yaw), s = std::sin(yaw);
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

/// Heading ψ of R: the yaw of its x axis projected on the horizontal plane, atan2(R₁₀, R₀₀)
/// (the ψ of the Z-Y-X Euler angles).
inline Scalar yawOf(const Matrix3& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace spwbc
