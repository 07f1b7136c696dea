#pragma once
/// @file joints.hpp
/// Joint types. Each is a stateless type with compile-time sizes NQ, NV and static functions:
///   transform(axis, q)              child-frame placement in the joint frame, M_J(q)
///   motion(axis, qd)                joint velocity S qd (child frame, [angular; linear])
///   subspace(axis)                  the 6×NV motion subspace S (child frame)
///   projectForce(axis, F)           Sᵀ F for a 6×k block of forces
///   integrate / difference / neutral / normalize    Lie-group operations on the joint's q
/// S is constant in the child frame for every joint here, so the joint bias cJ = Ṡ qd is zero
/// (JointModel below states the interface; a joint with Ṡ ≠ 0 declares constant_subspace = false).
///
/// Configuration and velocity layouts:
///   JointRevolute:  q = [angle],                          v = [rate]           (about `axis`)
///   JointRevoluteX/Y/Z: as JointRevolute, about the joint frame's x / y / z axis (compile time)
///   JointSpherical: q = [qx qy qz qw] (Eigen order),      v = omega (child frame)
///   JointFreeFlyer: q = [px py pz qx qy qz qw] (world),   v = [omega; v] in the child (body)
///                   frame, v = R^T d/dt p. MuJoCo uses [R v; omega] and (w,x,y,z): see
///                   docs/conventions.md.
///   JointFixed:     nq = nv = 0.
#include <concepts>
#include <limits>

#include "spwbc/spatial.hpp"

namespace spwbc {

enum class JointKind : std::uint8_t { Revolute, Spherical, FreeFlyer, Fixed };

constexpr const char* to_string(JointKind k) {
  switch (k) {
    case JointKind::Revolute: return "revolute";
    case JointKind::Spherical: return "spherical";
    case JointKind::FreeFlyer: return "free-flyer";
    case JointKind::Fixed: return "fixed";
  }
  return "unknown";
}

/// 1-DoF rotation about a fixed unit axis (model parameter, child = joint frame at q = 0).
struct JointRevolute {
  static constexpr JointKind kind = JointKind::Revolute;
  static constexpr int NQ = 1, NV = 1;

  template <class Q>
  static SE3 transform(const Vector3& axis, const Eigen::MatrixBase<Q>& q) {
    SE3 M;
    rotation(axis, q, M.R);
    return M;
  }
  /// Rotation by angle q about the unit axis a: R = c 1 + s [a]x + (1 - c) a aᵀ (Rodrigues), with
  /// shortcuts for the coordinate axes.
  template <class Q>
  static void rotation(const Vector3& a, const Eigen::MatrixBase<Q>& q, Matrix3& R) {
    Scalar s, c;
    sinCos(q[0], s, c);
    if (a.y() == 0.0 && a.z() == 0.0 && a.x() == 1.0) {
      R(0, 0) = 1; R(0, 1) = 0; R(0, 2) = 0;
      R(1, 0) = 0; R(1, 1) = c; R(1, 2) = -s;
      R(2, 0) = 0; R(2, 1) = s; R(2, 2) = c;
    } else if (a.x() == 0.0 && a.z() == 0.0 && a.y() == 1.0) {
      R(0, 0) = c; R(0, 1) = 0; R(0, 2) = s;
      R(1, 0) = 0; R(1, 1) = 1; R(1, 2) = 0;
      R(2, 0) = -s; R(2, 1) = 0; R(2, 2) = c;
    } else if (a.x() == 0.0 && a.y() == 0.0 && a.z() == 1.0) {
      R(0, 0) = c; R(0, 1) = -s; R(0, 2) = 0;
      R(1, 0) = s; R(1, 1) = c; R(1, 2) = 0;
      R(2, 0) = 0; R(2, 1) = 0; R(2, 2) = 1;
    } else {
      const Scalar k = 1.0 - c;
      R(0, 0) = c + k * a.x() * a.x();
      R(1, 1) = c + k * a.y() * a.y();
      R(2, 2) = c + k * a.z() * a.z();
      R(0, 1) = k * a.x() * a.y() - s * a.z(); R(1, 0) = k * a.x() * a.y() + s * a.z();
      R(0, 2) = k * a.x() * a.z() + s * a.y(); R(2, 0) = k * a.x() * a.z() - s * a.y();
      R(1, 2) = k * a.y() * a.z() - s * a.x(); R(2, 1) = k * a.y() * a.z() + s * a.x();
    }
  }
  template <class V>
  static Motion motion(const Vector3& axis, const Eigen::MatrixBase<V>& qd) {
    Motion m;
    m.head<3>() = axis * qd[0];
    m.tail<3>().setZero();
    return m;
  }
  static Mat<6, 1> subspace(const Vector3& axis) {
    Mat<6, 1> S;
    S << axis, Vector3::Zero();
    return S;
  }
  template <class F>
  static Eigen::Matrix<Scalar, 1, F::ColsAtCompileTime> projectForce(const Vector3& axis, const Eigen::MatrixBase<F>& f) {
    return axis.transpose() * f.template topRows<3>();
  }
  template <class Q, class V, class Out>
  static void integrate(const Eigen::MatrixBase<Q>& q, const Eigen::MatrixBase<V>& v, const Eigen::MatrixBase<Out>& out_) {
    const_cast<Eigen::MatrixBase<Out>&>(out_)[0] = q[0] + v[0];
  }
  template <class Q0, class Q1, class Out>
  static void difference(const Eigen::MatrixBase<Q0>& q0, const Eigen::MatrixBase<Q1>& q1, const Eigen::MatrixBase<Out>& out_) {
    const_cast<Eigen::MatrixBase<Out>&>(out_)[0] = q1[0] - q0[0];
  }
  template <class Out>
  static void neutral(const Eigen::MatrixBase<Out>& q_) { const_cast<Eigen::MatrixBase<Out>&>(q_)[0] = 0.0; }
  template <class Out>
  static void normalize(const Eigen::MatrixBase<Out>&) {}
};

/// Revolute joint about coordinate axis `Axis` (0 = x, 1 = y, 2 = z) of the joint frame, known at
/// compile time: the rotation needs one sincos and no axis test, S = e_Axis, Sᵀ f = f[Axis], and
/// the algorithms' placement, velocity and force steps use the structure of M_J(q) (see
/// model/joint_kernels.hpp). Model::axis of such a body holds Vector3::Unit(Axis) (set by Model's
/// constructor); the axis argument of the functions below is ignored. Same q, v layout as
/// JointRevolute, and the same kind, so code that switches on JointKind treats both alike.
template <int Axis>
struct JointRevoluteAxis : JointRevolute {
  static_assert(Axis >= 0 && Axis < 3, "Axis is 0 (x), 1 (y) or 2 (z)");
  static constexpr int axis_index = Axis;
  static Vector3 unitAxis() { return Vector3::Unit(Axis); }

  template <class Q>
  static SE3 transform(const Vector3& axis, const Eigen::MatrixBase<Q>& q) {
    SE3 M;
    rotation(axis, q, M.R);
    return M;
  }
  /// R = exp(q [e_Axis]x): identity on the Axis row/column, [c -s; s c] on the other two (cyclic order).
  template <class Q>
  static void rotation(const Vector3&, const Eigen::MatrixBase<Q>& q, Matrix3& R) {
    constexpr int a = (Axis + 1) % 3, b = (Axis + 2) % 3;
    Scalar s, c;
    sinCos(q[0], s, c);
    R.setZero();
    R(Axis, Axis) = 1;
    R(a, a) = c;
    R(a, b) = -s;
    R(b, a) = s;
    R(b, b) = c;
  }
  template <class V>
  static Motion motion(const Vector3&, const Eigen::MatrixBase<V>& qd) {
    Motion m = Motion::Zero();
    m[Axis] = qd[0];
    return m;
  }
  static Mat<6, 1> subspace(const Vector3&) { return Mat<6, 1>::Unit(Axis); }
  template <class F>
  static Eigen::Matrix<Scalar, 1, F::ColsAtCompileTime> projectForce(const Vector3&, const Eigen::MatrixBase<F>& f) {
    return f.row(Axis);
  }
};
using JointRevoluteX = JointRevoluteAxis<0>;
using JointRevoluteY = JointRevoluteAxis<1>;
using JointRevoluteZ = JointRevoluteAxis<2>;

namespace detail {
/// R = rotation of the unit quaternion q / |q|, q = (x, y, z, w) = (v, w) of any non-zero norm,
/// without forming q / |q|: R = 1 + s (w [v]x + [v]x²) with s = 2 / |q|² (for |q| = 1 the usual
/// 1 + 2 w [v]x + 2 [v]x²; one division and no square root, whose latency sat on the forward
/// kinematics' critical path: docs/benchmarks.md). q = 0 gives the identity, as normalising q
/// first did, and so does |q| < 1.5e-154 (|q|² below the smallest normal double, where 2 / |q|²
/// would overflow).
template <class Q>
SPWBC_INLINE void rotationOfQuaternion(const Eigen::MatrixBase<Q>& q4, Matrix3& R) {
  const Scalar x = q4[0], y = q4[1], z = q4[2], w = q4[3];
  const Scalar n2 = x * x + y * y + z * z + w * w;
  const Scalar s = n2 >= std::numeric_limits<Scalar>::min() ? 2.0 / n2 : 0.0;
  const Scalar tx = s * x, ty = s * y, tz = s * z;
  const Scalar twx = tx * w, twy = ty * w, twz = tz * w;
  const Scalar txx = tx * x, txy = ty * x, txz = tz * x;
  const Scalar tyy = ty * y, tyz = tz * y, tzz = tz * z;
  R(0, 0) = 1.0 - (tyy + tzz);
  R(0, 1) = txy - twz;
  R(0, 2) = txz + twy;
  R(1, 0) = txy + twz;
  R(1, 1) = 1.0 - (txx + tzz);
  R(1, 2) = tyz - twx;
  R(2, 0) = txz - twy;
  R(2, 1) = tyz + twx;
  R(2, 2) = 1.0 - (txx + tyy);
}
template <class Q>
inline Quaternion quatFrom(const Eigen::MatrixBase<Q>& q4) {  // (x, y, z, w) storage
  return Quaternion(q4[3], q4[0], q4[1], q4[2]);
}
template <class Out>
inline void quatTo(const Quaternion& q, const Eigen::MatrixBase<Out>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_);
  out[0] = q.x(); out[1] = q.y(); out[2] = q.z(); out[3] = q.w();
}
}  // namespace detail

/// 3-DoF ball joint, unit quaternion (x, y, z, w); velocity = angular velocity in the child frame.
struct JointSpherical {
  static constexpr JointKind kind = JointKind::Spherical;
  static constexpr int NQ = 4, NV = 3;

  template <class Q>
  static SE3 transform(const Vector3& axis, const Eigen::MatrixBase<Q>& q) {
    SE3 M;
    rotation(axis, q, M.R);
    return M;
  }
  /// Rotation matrix of the (normalised) quaternion q = (x, y, z, w).
  template <class Q>
  static void rotation(const Vector3&, const Eigen::MatrixBase<Q>& q, Matrix3& R) {
    detail::rotationOfQuaternion(q, R);
  }
  template <class V>
  static Motion motion(const Vector3&, const Eigen::MatrixBase<V>& qd) {
    Motion m;
    m.head<3>() = qd;
    m.tail<3>().setZero();
    return m;
  }
  static Mat<6, 3> subspace(const Vector3&) {
    Mat<6, 3> S;
    S << Matrix3::Identity(), Matrix3::Zero();
    return S;
  }
  template <class F>
  static Eigen::Matrix<Scalar, 3, F::ColsAtCompileTime> projectForce(const Vector3&, const Eigen::MatrixBase<F>& f) {
    return f.template topRows<3>();
  }
  /// q ⊕ v = q · exp(v) (body-frame increment).
  template <class Q, class V, class Out>
  static void integrate(const Eigen::MatrixBase<Q>& q, const Eigen::MatrixBase<V>& v, const Eigen::MatrixBase<Out>& out) {
    detail::quatTo((detail::quatFrom(q) * quatExp(v)).normalized(), out);
  }
  /// q1 ⊖ q0 = log(q0⁻¹ q1).
  template <class Q0, class Q1, class Out>
  static void difference(const Eigen::MatrixBase<Q0>& q0, const Eigen::MatrixBase<Q1>& q1, const Eigen::MatrixBase<Out>& out_) {
    const_cast<Eigen::MatrixBase<Out>&>(out_) = quatLog(detail::quatFrom(q0).conjugate() * detail::quatFrom(q1));
  }
  template <class Out>
  static void neutral(const Eigen::MatrixBase<Out>& q_) {
    auto& q = const_cast<Eigen::MatrixBase<Out>&>(q_);
    q << 0.0, 0.0, 0.0, 1.0;
  }
  template <class Out>
  static void normalize(const Eigen::MatrixBase<Out>& q_) {
    auto& q = const_cast<Eigen::MatrixBase<Out>&>(q_);
    const Scalar n = q.norm();
    if (n > 0) q /= n; else neutral(q_);
  }
};

/// 6-DoF floating base. q = [p (world); quat (x,y,z,w)], v = body-frame [omega; v].
/// The group is R³ × SO(3) with body-frame increments: q ⊕ v = (p + R v_lin, R exp(omega)).
struct JointFreeFlyer {
  static constexpr JointKind kind = JointKind::FreeFlyer;
  static constexpr int NQ = 7, NV = 6;

  template <class Q>
  static SE3 transform(const Vector3&, const Eigen::MatrixBase<Q>& q) {
    SE3 M;
    detail::rotationOfQuaternion(q.template tail<4>(), M.R);
    M.p = q.template head<3>();
    return M;
  }
  template <class V>
  static Motion motion(const Vector3&, const Eigen::MatrixBase<V>& qd) { return qd; }
  static Mat<6, 6> subspace(const Vector3&) { return Mat<6, 6>::Identity(); }
  template <class F>
  static Eigen::Matrix<Scalar, 6, F::ColsAtCompileTime> projectForce(const Vector3&, const Eigen::MatrixBase<F>& f) {
    return f;
  }
  template <class Q, class V, class Out>
  static void integrate(const Eigen::MatrixBase<Q>& q, const Eigen::MatrixBase<V>& v, const Eigen::MatrixBase<Out>& out_) {
    auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_);
    const Quaternion quat = detail::quatFrom(q.template tail<4>()).normalized();
    const Vector3 p = q.template head<3>() + quat.toRotationMatrix() * v.template tail<3>();
    detail::quatTo((quat * quatExp(v.template head<3>())).normalized(), out.template tail<4>());
    out.template head<3>() = p;
  }
  template <class Q0, class Q1, class Out>
  static void difference(const Eigen::MatrixBase<Q0>& q0, const Eigen::MatrixBase<Q1>& q1, const Eigen::MatrixBase<Out>& out_) {
    auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_);
    const Quaternion a = detail::quatFrom(q0.template tail<4>()).normalized();
    const Quaternion b = detail::quatFrom(q1.template tail<4>()).normalized();
    out.template head<3>() = quatLog(a.conjugate() * b);
    out.template tail<3>() = a.toRotationMatrix().transpose() * (q1.template head<3>() - q0.template head<3>());
  }
  template <class Out>
  static void neutral(const Eigen::MatrixBase<Out>& q_) {
    auto& q = const_cast<Eigen::MatrixBase<Out>&>(q_);
    q << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  }
  template <class Out>
  static void normalize(const Eigen::MatrixBase<Out>& q_) {
    auto& q = const_cast<Eigen::MatrixBase<Out>&>(q_);
    JointSpherical::normalize(q.template tail<4>());
  }
};

/// Rigid attachment (nq = nv = 0): a body welded to its parent at the joint placement.
struct JointFixed {
  static constexpr JointKind kind = JointKind::Fixed;
  static constexpr int NQ = 0, NV = 0;
  template <class Q>
  static SE3 transform(const Vector3&, const Eigen::MatrixBase<Q>&) { return SE3(); }
  template <class V>
  static Motion motion(const Vector3&, const Eigen::MatrixBase<V>&) { return Motion::Zero(); }
  static Mat<6, 0> subspace(const Vector3&) { return {}; }
  template <class F>
  static Eigen::Matrix<Scalar, 0, F::ColsAtCompileTime> projectForce(const Vector3&, const Eigen::MatrixBase<F>&) {
    return {};
  }
  template <class Q, class V, class Out>
  static void integrate(const Eigen::MatrixBase<Q>&, const Eigen::MatrixBase<V>&, const Eigen::MatrixBase<Out>&) {}
  template <class Q0, class Q1, class Out>
  static void difference(const Eigen::MatrixBase<Q0>&, const Eigen::MatrixBase<Q1>&, const Eigen::MatrixBase<Out>&) {}
  template <class Out>
  static void neutral(const Eigen::MatrixBase<Out>&) {}
  template <class Out>
  static void normalize(const Eigen::MatrixBase<Out>&) {}
};

/// Whether J's motion subspace is constant in the child frame (Ṡ = 0, joint bias cJ = 0). Joints
/// declare `static constexpr bool constant_subspace = false` otherwise; the algorithms then need
/// the joint's per-tick data (S(q), cJ) and reject such joints at compile time until they have it.
template <class J>
constexpr bool hasConstantSubspace() {
  if constexpr (requires { J::constant_subspace; }) return J::constant_subspace;
  else return true;
}

/// Per-joint data of joint type J: what a joint computes from its q once per tick and the
/// algorithms reuse. Empty for the joints here (their S is constant and their M_J(q) lives in
/// Data::liMi); a joint with Ṡ ≠ 0 specialises it (S(q), cJ).
template <class J>
struct JointData {};

/// The interface every joint type provides (the algorithms use nothing else): sizes, kind, the
/// placement M_J(q), S q̇, S, Sᵀ F and the Lie-group operations on its q.
template <class J>
concept JointModel = requires(const Vector3& axis, const Vec<J::NQ>& q, const Vec<J::NV>& qd, const Mat<6, 2>& F,
                              Vec<J::NQ>& qout, Vec<J::NV>& vout) {
  { J::kind } -> std::convertible_to<JointKind>;
  { J::NQ } -> std::convertible_to<int>;
  { J::NV } -> std::convertible_to<int>;
  { J::transform(axis, q) } -> std::convertible_to<SE3>;
  { J::motion(axis, qd) } -> std::convertible_to<Motion>;
  { J::subspace(axis) } -> std::convertible_to<Mat<6, J::NV>>;
  { J::projectForce(axis, F) } -> std::convertible_to<Mat<J::NV, 2>>;
  J::integrate(q, qd, qout);
  J::difference(q, q, vout);
  J::neutral(qout);
  J::normalize(qout);
};
/// A revolute joint whose axis is a compile-time coordinate axis (JointRevoluteX/Y/Z).
template <class J>
concept AxisAlignedJoint = JointModel<J> && requires { J::axis_index; };

static_assert(JointModel<JointRevolute> && JointModel<JointRevoluteX> && JointModel<JointSpherical> &&
              JointModel<JointFreeFlyer> && JointModel<JointFixed>);
static_assert(AxisAlignedJoint<JointRevoluteZ> && !AxisAlignedJoint<JointRevolute>);

}  // namespace spwbc
