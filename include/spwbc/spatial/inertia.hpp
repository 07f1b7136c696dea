#pragma once
/// @file inertia.hpp
/// Spatial inertia of a rigid body about a frame origin O (Featherstone eq. 2.63, [angular; linear]):
///   I_O = [ I_o   [h]x ; [h]xᵀ  m 1 ],  h = m c,  I_o = I_c - m [c]x²
/// stored as (m, h, I_o) so that sums (composite inertias) are plain additions.
#include "spwbc/spatial/se3.hpp"

namespace spwbc {

struct Inertia {
  Scalar m = 0.0;                  ///< mass [kg]
  Vector3 h = Vector3::Zero();     ///< first moment m c [kg m]
  Matrix3 I = Matrix3::Zero();     ///< rotational inertia about the frame origin [kg m²]

  static Inertia Zero() { return Inertia(); }
  /// From mass, centre of mass c (in this frame) and rotational inertia about the CoM, I_c.
  static Inertia FromMassComInertia(Scalar mass, const Vector3& c, const Matrix3& Ic) {
    Inertia Y;
    Y.m = mass;
    Y.h = mass * c;
    Y.I = Ic - mass * skewSquare(c, c);
    return Y;
  }
  Vector3 com() const { return m > 0 ? Vector3(h / m) : Vector3::Zero(); }
  /// Rotational inertia about the centre of mass.
  Matrix3 inertiaAboutCom() const { return m > 0 ? Matrix3(I + skewSquare(h, h) / m) : I; }

  SPWBC_KERNEL_INLINE Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  Inertia operator+(const Inertia& o) const {
    Inertia r = *this;
    r += o;
    return r;
  }

  /// Momentum f = I_O v = [I_o w + h × v_lin; m v_lin - h × w].
  SPWBC_KERNEL_INLINE Force operator*(const Motion& v) const {
    const Scalar w0 = v[0], w1 = v[1], w2 = v[2], u0 = v[3], u1 = v[4], u2 = v[5];
    Force f;
    f[0] = I(0, 0) * w0 + I(0, 1) * w1 + I(0, 2) * w2 + (h[1] * u2 - h[2] * u1);
    f[1] = I(1, 0) * w0 + I(1, 1) * w1 + I(1, 2) * w2 + (h[2] * u0 - h[0] * u2);
    f[2] = I(2, 0) * w0 + I(2, 1) * w1 + I(2, 2) * w2 + (h[0] * u1 - h[1] * u0);
    f[3] = m * u0 - (h[1] * w2 - h[2] * w1);
    f[4] = m * u1 - (h[2] * w0 - h[0] * w2);
    f[5] = m * u2 - (h[0] * w1 - h[1] * w0);
    return f;
  }

  /// The 6×6 matrix.
  Matrix6 matrix() const {
    Matrix6 M;
    M.topLeftCorner<3, 3>() = I;
    M.topRightCorner<3, 3>() = skew(h);
    M.bottomLeftCorner<3, 3>() = skew(h).transpose();
    M.bottomRightCorner<3, 3>() = m * Matrix3::Identity();
    return M;
  }

  /// Expressed in frame a, given aMb (this inertia in frame b): aX*b I bXa (Featherstone eq. 2.66).
  /// With h_r = R h: m' = m, h' = h_r + m p, I' = R I Rᵀ - ([p]x[h_r]x + [h_r]x[p]x + m [p]x²).
  /// Written with [a]x[b]x = b aᵀ - (a·b) 1 and u = h_r + m p / 2 as
  ///   I' = R I Rᵀ - (u pᵀ + p uᵀ) + 2 (p·u) 1,
  /// with R I Rᵀ from its six distinct entries (I and I' symmetric). Writes r (which must not alias
  /// *this). Out of line, so that callers that are not hot keep one copy; the CRBA's loop over the
  /// bodies inlines transformedToInline once (docs/benchmarks.md).
  SPWBC_NOINLINE void transformedTo(const SE3& aMb, Inertia& r) const { transformedToInline(aMb, r); }
  SPWBC_INLINE void transformedToInline(const SE3& aMb, Inertia& r) const {
    const Matrix3& R = aMb.R;
    const Vector3& p = aMb.p;
    const Vector3 hr = R * h;
    const Vector3 u = hr + (0.5 * m) * p;
    const Scalar pu2 = 2.0 * p.dot(u);
    Scalar T[3][3];  // T = R I (I symmetric)
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) T[a][k] = R(a, 0) * I(k, 0) + R(a, 1) * I(k, 1) + R(a, 2) * I(k, 2);
    for (int j = 0; j < 3; ++j)
      for (int a = j; a < 3; ++a) {
        const Scalar s = T[a][0] * R(j, 0) + T[a][1] * R(j, 1) + T[a][2] * R(j, 2) - (u[a] * p[j] + p[a] * u[j]) +
                         (a == j ? pu2 : 0.0);
        r.I(a, j) = s;
        r.I(j, a) = s;
      }
    r.m = m;
    r.h = hr + m * p;
  }
  Inertia transformed(const SE3& aMb) const {
    Inertia r;
    transformedTo(aMb, r);
    return r;
  }
};

}  // namespace spwbc
