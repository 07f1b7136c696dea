#pragma once
/// @file se3.hpp
/// Rigid transforms aMb = (R, p): a point x_b in frame b is R x_b + p in frame a.
/// Their action on motion vectors is the Plücker transform aXb = [R 0; [p]x R R], on force
/// vectors aXb* = [R [p]x R; 0 R] (Featherstone, order [angular; linear]).
#include "spwbc/spatial/motion.hpp"
#include "spwbc/spatial/skew.hpp"

namespace spwbc {

struct SE3 {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();

  SE3() = default;
  SE3(const Matrix3& R_, const Vector3& p_) : R(R_), p(p_) {}
  static SE3 Identity() { return SE3(); }

  /// Composition aMc = aMb * bMc.
  SPWBC_KERNEL_INLINE SE3 operator*(const SE3& b) const { return SE3(R * b.R, R * b.p + p); }
  SE3 inverse() const { return SE3(R.transpose(), -(R.transpose() * p)); }
  /// bMa^-1 * bMc computed without forming the inverse: this^-1 * b.
  SE3 actInv(const SE3& b) const { return SE3(R.transpose() * b.R, R.transpose() * (b.p - p)); }

  Vector3 actPoint(const Vector3& x) const { return R * x + p; }
  Vector3 actInvPoint(const Vector3& x) const { return R.transpose() * (x - p); }

  /// aXb m: motion from frame b to frame a.
  SPWBC_KERNEL_INLINE Motion actMotion(const Motion& m) const {
    Motion r;
    r.head<3>().noalias() = R * m.head<3>();
    r.tail<3>().noalias() = R * m.tail<3>();
    r.tail<3>() += p.cross(r.head<3>());
    return r;
  }
  /// bXa m: motion from frame a to frame b: [Rᵀ w; Rᵀ (v - p × w)].
  SPWBC_KERNEL_INLINE Motion actInvMotion(const Motion& m) const {
    const Scalar w0 = m[0], w1 = m[1], w2 = m[2];
    const Scalar t0 = m[3] - (p[1] * w2 - p[2] * w1);
    const Scalar t1 = m[4] - (p[2] * w0 - p[0] * w2);
    const Scalar t2 = m[5] - (p[0] * w1 - p[1] * w0);
    Motion r;
    r[0] = R(0, 0) * w0 + R(1, 0) * w1 + R(2, 0) * w2;
    r[1] = R(0, 1) * w0 + R(1, 1) * w1 + R(2, 1) * w2;
    r[2] = R(0, 2) * w0 + R(1, 2) * w1 + R(2, 2) * w2;
    r[3] = R(0, 0) * t0 + R(1, 0) * t1 + R(2, 0) * t2;
    r[4] = R(0, 1) * t0 + R(1, 1) * t1 + R(2, 1) * t2;
    r[5] = R(0, 2) * t0 + R(1, 2) * t1 + R(2, 2) * t2;
    return r;
  }
  /// aXb* f: force from frame b to frame a: [R n + p × (R f); R f].
  SPWBC_KERNEL_INLINE Force actForce(const Force& f) const {
    const Scalar f0 = R(0, 0) * f[3] + R(0, 1) * f[4] + R(0, 2) * f[5];
    const Scalar f1 = R(1, 0) * f[3] + R(1, 1) * f[4] + R(1, 2) * f[5];
    const Scalar f2 = R(2, 0) * f[3] + R(2, 1) * f[4] + R(2, 2) * f[5];
    Force r;
    r[0] = R(0, 0) * f[0] + R(0, 1) * f[1] + R(0, 2) * f[2] + (p[1] * f2 - p[2] * f1);
    r[1] = R(1, 0) * f[0] + R(1, 1) * f[1] + R(1, 2) * f[2] + (p[2] * f0 - p[0] * f2);
    r[2] = R(2, 0) * f[0] + R(2, 1) * f[1] + R(2, 2) * f[2] + (p[0] * f1 - p[1] * f0);
    r[3] = f0;
    r[4] = f1;
    r[5] = f2;
    return r;
  }
  /// bXa* f: force from frame a to frame b.
  Force actInvForce(const Force& f) const {
    Force r;
    r.tail<3>().noalias() = R.transpose() * f.tail<3>();
    r.head<3>().noalias() = R.transpose() * (f.head<3>() - p.cross(f.tail<3>()));
    return r;
  }

  /// The 6×6 Plücker matrix aXb acting on motion vectors.
  Matrix6 toActionMatrix() const {
    Matrix6 X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>().setZero();
    X.bottomLeftCorner<3, 3>().noalias() = skew(p) * R;
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }

  bool isApprox(const SE3& o, Scalar tol = 1e-12) const {
    return R.isApprox(o.R, tol) && p.isApprox(o.p, tol);
  }
};

/// out = aXb in, column-wise, for 6×k blocks of motion vectors (Jacobians, subspaces).
/// `in` and `out` may be the same block.
template <class In, class Out>
inline void actMotionBlock(const SE3& M, const Eigen::MatrixBase<In>& in, const Eigen::MatrixBase<Out>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_);
  for (Eigen::Index k = 0; k < in.cols(); ++k) {
    const Vector3 w = M.R * in.template block<3, 1>(0, k);
    const Vector3 v = M.R * in.template block<3, 1>(3, k) + M.p.cross(w);
    out.template block<3, 1>(0, k) = w;
    out.template block<3, 1>(3, k) = v;
  }
}

/// out = bXa in, column-wise, for 6×k blocks of motion vectors. `in` and `out` may alias.
template <class In, class Out>
inline void actInvMotionBlock(const SE3& M, const Eigen::MatrixBase<In>& in, const Eigen::MatrixBase<Out>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_);
  for (Eigen::Index k = 0; k < in.cols(); ++k) {
    const Vector3 w = in.template block<3, 1>(0, k);
    const Vector3 v = in.template block<3, 1>(3, k) - M.p.cross(w);
    out.template block<3, 1>(0, k).noalias() = M.R.transpose() * w;
    out.template block<3, 1>(3, k).noalias() = M.R.transpose() * v;
  }
}

/// out = aXb* in, column-wise, for 6×k blocks of force vectors. `in` and `out` may alias.
template <class In, class Out>
inline void actForceBlock(const SE3& M, const Eigen::MatrixBase<In>& in, const Eigen::MatrixBase<Out>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_);
  for (Eigen::Index k = 0; k < in.cols(); ++k) {
    const Vector3 f = M.R * in.template block<3, 1>(3, k);
    const Vector3 n = M.R * in.template block<3, 1>(0, k) + M.p.cross(f);
    out.template block<3, 1>(0, k) = n;
    out.template block<3, 1>(3, k) = f;
  }
}

}  // namespace spwbc
