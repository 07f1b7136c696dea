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
  SE3 operator*(const SE3& b) const { return SE3(R * b.R, R * b.p + p); }
  SE3 inverse() const { return SE3(R.transpose(), -(R.transpose() * p)); }
  /// bMa^-1 * bMc computed without forming the inverse: this^-1 * b.
  SE3 actInv(const SE3& b) const { return SE3(R.transpose() * b.R, R.transpose() * (b.p - p)); }

  Vector3 actPoint(const Vector3& x) const { return R * x + p; }
  Vector3 actInvPoint(const Vector3& x) const { return R.transpose() * (x - p); }

  /// aXb m: motion from frame b to frame a.
  Motion actMotion(const Motion& m) const {
    Motion r;
    r.head<3>().noalias() = R * m.head<3>();
    r.tail<3>().noalias() = R * m.tail<3>();
    r.tail<3>() += p.cross(r.head<3>());
    return r;
  }
  /// bXa m: motion from frame a to frame b.
  Motion actInvMotion(const Motion& m) const {
    Motion r;
    r.head<3>().noalias() = R.transpose() * m.head<3>();
    r.tail<3>().noalias() = R.transpose() * (m.tail<3>() - p.cross(m.head<3>()));
    return r;
  }
  /// aXb* f: force from frame b to frame a.
  Force actForce(const Force& f) const {
    Force r;
    r.tail<3>().noalias() = R * f.tail<3>();
    r.head<3>().noalias() = R * f.head<3>();
    r.head<3>() += p.cross(r.tail<3>());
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
