#pragma once
/// @file skew.hpp
/// Skew-symmetric cross-product matrix [x]x with [x]x y = x × y.
#include "spwbc/config.hpp"

namespace spwbc {

/// [x]x, the matrix of the cross product: skew(x) * y == x.cross(y).
inline Matrix3 skew(const Vector3& x) {
  Matrix3 S;
  S << 0.0, -x.z(), x.y(),
       x.z(), 0.0, -x.x(),
      -x.y(), x.x(), 0.0;
  return S;
}

/// Inverse of skew() on the skew-symmetric part of M: vee(skew(x)) == x.
inline Vector3 unskew(const Matrix3& M) {
  return Vector3(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1)) * 0.5;
}

/// [a]x [b]x computed without forming the two matrices: a bᵀ - (a·b) I.
inline Matrix3 skewSquare(const Vector3& a, const Vector3& b) {
  Matrix3 M = b * a.transpose();
  M.diagonal().array() -= a.dot(b);
  return M;
}

}  // namespace spwbc
