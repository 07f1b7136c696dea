#pragma once
// A synthetic legged-robot run for the estimator tests: an analytic base motion (sinusoidal
// position and ZYX Euler angles) with two feet fixed on the ground, the IMU generated from its
// analytic derivatives (seeded white noise + constant biases), and the leg-kinematics measurement
// s_i = Rᵀ (d_i − p) + noise. Independent of the filter: nothing here uses its models.
#include <spwbc/estimation/bloesch_ekf.hpp>

#include "reference_estimator.hpp"  // BloeschEkf<2>: compiled once in spwbc_reference_controllers

#include <cmath>
#include <random>

namespace spwbc::test {

struct SyntheticRun {
  // Trajectory: p(t) = p0 + A ⊙ sin(ω t + φ),  (roll, pitch, yaw)(t) = B ⊙ sin(ω_e t + φ_e).
  Vector3 p0 = Vector3(0.0, 0.0, 0.9), A = Vector3(0.03, 0.04, 0.02), w = Vector3(2.1, 3.3, 4.0),
          ph = Vector3(0.3, 1.1, 0.0);
  Vector3 B = Vector3(0.05, 0.08, 0.10), we = Vector3(2.7, 1.9, 1.3), phe = Vector3(0.0, 0.5, 1.0);
  Vector3 g = Vector3(0, 0, -9.81);
  std::array<Vector3, 2> feet{Vector3(0.05, 0.1, 0.0), Vector3(-0.02, -0.1, 0.0)};
  // Sensors (per sample at 1 kHz) and biases.
  Scalar gyro_sigma = 7.7e-3, acc_sigma = 0.054, kin_sigma = 1e-3;
  Vector3 gyro_bias = Vector3(0.004, -0.003, 0.002), acc_bias = Vector3(0.03, -0.02, 0.05);
  std::mt19937 rng{20250101u};
  std::normal_distribution<Scalar> n{0, 1};

  Vector3 position(Scalar t) const { return p0 + A.cwiseProduct((w * t + ph).array().sin().matrix()); }
  Vector3 velocity(Scalar t) const {
    return A.cwiseProduct(w).cwiseProduct((w * t + ph).array().cos().matrix());
  }
  Vector3 acceleration(Scalar t) const {
    return -A.cwiseProduct(w).cwiseProduct(w).cwiseProduct((w * t + ph).array().sin().matrix());
  }
  Vector3 euler(Scalar t) const { return B.cwiseProduct((we * t + phe).array().sin().matrix()); }
  Vector3 eulerRate(Scalar t) const { return B.cwiseProduct(we).cwiseProduct((we * t + phe).array().cos().matrix()); }
  /// R = Rz(yaw) Ry(pitch) Rx(roll).
  Matrix3 rotation(Scalar t) const {
    const Vector3 e = euler(t);
    return (Eigen::AngleAxisd(e.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(e.y(), Vector3::UnitY()) *
            Eigen::AngleAxisd(e.x(), Vector3::UnitX()))
        .toRotationMatrix();
  }
  /// Body-frame angular velocity of the ZYX Euler angles (textbook kinematic equation).
  Vector3 omegaBody(Scalar t) const {
    const Vector3 e = euler(t), de = eulerRate(t);
    const Scalar sr = std::sin(e.x()), cr = std::cos(e.x()), sp = std::sin(e.y()), cp = std::cos(e.y());
    return Vector3(de.x() - de.z() * sp, de.y() * cr + de.z() * sr * cp, -de.y() * sr + de.z() * cr * cp);
  }
  /// The IMU over [t, t + dt], sampled at the interval's midpoint (as an averaging IMU delivers it).
  hardware::ImuReading imu(Scalar t, Scalar dt, bool noisy = true) {
    const Scalar tm = t + 0.5 * dt;
    hardware::ImuReading r;
    r.gyro = omegaBody(tm);
    r.acc = rotation(tm).transpose() * (acceleration(tm) - g);
    if (noisy)
      for (int k = 0; k < 3; ++k) {
        r.gyro[k] += gyro_bias[k] + gyro_sigma * n(rng);
        r.acc[k] += acc_bias[k] + acc_sigma * n(rng);
      }
    return r;
  }
  /// Leg kinematics of foot i at time t (base frame), with noise.
  Vector3 kinematics(int i, Scalar t, const Vector3& foot_world) {
    Vector3 s = rotation(t).transpose() * (foot_world - position(t));
    for (int k = 0; k < 3; ++k) s[k] += kin_sigma * n(rng);
    (void)i;
    return s;
  }
};

/// Roll and pitch error [rad] of an estimate R_hat against R (the tilt of the gravity direction:
/// the observable part of the orientation error).
inline Scalar tiltError(const Matrix3& R_hat, const Matrix3& R) {
  const Vector3 z_hat = R_hat.transpose() * Vector3::UnitZ(), z = R.transpose() * Vector3::UnitZ();
  return std::atan2(z_hat.cross(z).norm(), z_hat.dot(z));
}

}  // namespace spwbc::test
