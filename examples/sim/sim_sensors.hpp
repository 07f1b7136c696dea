#pragma once
/// @file sim_sensors.hpp
/// Simulated sensors of the biped in MuJoCo: what a real robot measures, for the state estimator
/// (spwbc/estimation). From the backend's mjModel / mjData after each control period:
///
///   IMU at the pelvis frame (origin and axes):
///     ImuModel::Integrated     (default) the mean rates over the last control period, as an IMU
///                              with internal integration (Δθ, Δv) delivers them:
///                              ω̃ = Log(R_prevᵀ R) / dt,  f̃ = R_prevᵀ ((ṗ − ṗ_prev) / dt − g)
///                              (R, ṗ: the free joint's orientation and origin velocity);
///     ImuModel::Instantaneous  the backend's samples at the current state: body-frame ω and
///                              mj_objectAcceleration after mj_rnePostConstraint.
///     plus white noise, a bias (initial value + random walk) and quantisation per axis.
///   Encoders (the 12 actuated joints, motor side): q̃ = quantise(q + bias + drift + noise),
///     ṽ = quantise(v + noise).
///
/// Seeded (std::mt19937), so a run is reproducible. The reading has has_ground_truth = false:
/// ground truth stays in the backend (MujocoBackend::read(), trueState()) for evaluation only.
/// Example code (allocates nothing per tick, but is not part of include/).
#include <mujoco_backend.hpp>

#include <spwbc/spatial/so3.hpp>

#include <cmath>
#include <random>

namespace spwbc::sim {

enum class ImuModel { Integrated, Instantaneous };

/// Per-sample noise of one 3-axis sensor (at the control rate), its bias and its quantum.
struct SensorNoise3 {
  Scalar sigma = 0;                    ///< white noise, per sample
  Vector3 bias = Vector3::Zero();      ///< initial bias
  Scalar bias_walk = 0;                ///< bias random walk [unit/√s]
  Scalar quantum = 0;                  ///< resolution (0: none)
};

struct EncoderNoise {
  Scalar q_sigma = 0;          ///< position white noise [rad]
  Scalar q_bias = 0;           ///< each joint's constant offset drawn uniformly in ±q_bias [rad]
  Scalar q_bias_walk = 0;      ///< offset random walk [rad/√s]
  Scalar q_quantum = 2 * 3.14159265358979323846 / 16384;  ///< 14-bit absolute encoder
  Scalar v_sigma = 0.02;       ///< velocity white noise [rad/s]
  Scalar v_quantum = 0;
};

/// Defaults: a MEMS IMU of the BMI088 class sampled at 1 kHz (gyro 2.4e-4 rad/s/√Hz, accelerometer
/// 1.7e-3 m/s²/√Hz, ±500 °/s and ±6 g on 16 bits), calibrated biases of a few mrad/s and mg.
struct SimSensorOptions {
  ImuModel imu_model = ImuModel::Integrated;
  SensorNoise3 gyro{7.7e-3, Vector3(0.003, -0.002, 0.004), 1e-5, 2.7e-4};   ///< [rad/s]
  SensorNoise3 acc{0.054, Vector3(0.02, -0.015, 0.03), 1e-4, 1.8e-3};       ///< [m/s²]
  EncoderNoise encoder{};
  unsigned seed = 1;
  Vector3 gravity = Vector3(0, 0, -9.81);
  /// Standard deviation of one encoder position error (noise and quantisation, σ² + q²/12): what
  /// the estimator's R = J Σ Jᵀ + R_0 needs.
  Scalar encoderSigma() const {
    return std::sqrt(encoder.q_sigma * encoder.q_sigma + encoder.q_quantum * encoder.q_quantum / 12);
  }
};

/// Sensors of one robot's MuJoCo backend (MujocoBackendT<Robot>).
template <class Backend>
class SimSensorsT {
 public:
  static constexpr int kNumActuated = Backend::kNumActuated;
  using Reading = typename Backend::Reading;

  explicit SimSensorsT(const SimSensorOptions& o = {}) : opt_(o) {}

  /// Back to the initial biases and the current base state of `robot` (call after a backend reset).
  void reset(const Backend& robot) {
    rng_.seed(opt_.seed);
    n_.reset();
    gyro_bias_ = opt_.gyro.bias;
    acc_bias_ = opt_.acc.bias;
    std::uniform_real_distribution<Scalar> u(-1, 1);
    for (int i = 0; i < kNumActuated; ++i) q_bias_[i] = opt_.encoder.q_bias * u(rng_);
    baseState(robot, R_prev_, pdot_prev_);
    initialized_ = true;
  }

  /// The sensor reading at the backend's current time (call once per control period, after
  /// step()); true_imu() holds the same IMU without noise, bias and quantisation.
  Reading read(Backend& robot) {
    if (!initialized_) reset(robot);
    const Reading truth = robot.read();
    const Scalar dt = robot.period();
    Reading r;
    r.time = truth.time;
    r.has_ground_truth = false;
    if (opt_.imu_model == ImuModel::Integrated) {
      Matrix3 R;
      Vector3 pdot;
      baseState(robot, R, pdot);
      true_imu_.gyro = log3(R_prev_.transpose() * R) / dt;
      true_imu_.acc = R_prev_.transpose() * ((pdot - pdot_prev_) / dt - opt_.gravity);
      true_imu_.quat = Quaternion(R);
      R_prev_ = R;
      pdot_prev_ = pdot;
    } else {
      true_imu_ = truth.imu;
    }
    const Scalar sq = std::sqrt(dt);
    for (int k = 0; k < 3; ++k) {
      gyro_bias_[k] += opt_.gyro.bias_walk * sq * n_(rng_);
      acc_bias_[k] += opt_.acc.bias_walk * sq * n_(rng_);
      r.imu.gyro[k] = quantise(true_imu_.gyro[k] + gyro_bias_[k] + opt_.gyro.sigma * n_(rng_), opt_.gyro.quantum);
      r.imu.acc[k] = quantise(true_imu_.acc[k] + acc_bias_[k] + opt_.acc.sigma * n_(rng_), opt_.acc.quantum);
    }
    r.imu.quat = true_imu_.quat;  // an IMU's own attitude filter output: not used by the estimator
    const EncoderNoise& e = opt_.encoder;
    for (int i = 0; i < kNumActuated; ++i) {
      q_bias_[i] += e.q_bias_walk * sq * n_(rng_);
      r.q_act[i] = quantise(truth.q_act[i] + q_bias_[i] + e.q_sigma * n_(rng_), e.q_quantum);
      r.v_act[i] = quantise(truth.v_act[i] + e.v_sigma * n_(rng_), e.v_quantum);
    }
    return r;
  }

  const hardware::ImuReading& trueImu() const { return true_imu_; }
  const Vector3& gyroBias() const { return gyro_bias_; }  ///< current true biases (evaluation)
  const Vector3& accBias() const { return acc_bias_; }
  const SimSensorOptions& options() const { return opt_; }

 private:
  static Scalar quantise(Scalar x, Scalar q) { return q > 0 ? q * std::round(x / q) : x; }

  /// Pelvis orientation (world ← base) and origin velocity (world) from the free joint.
  static void baseState(const Backend& robot, Matrix3& R, Vector3& pdot) {
    const mjData* d = robot.mjDataPtr();
    const int a = robot.qposAdr(0), dv = robot.dofAdr(0);
    R = Quaternion(d->qpos[a + 3], d->qpos[a + 4], d->qpos[a + 5], d->qpos[a + 6]).normalized().toRotationMatrix();
    pdot = Vector3(d->qvel[dv], d->qvel[dv + 1], d->qvel[dv + 2]);
  }

  SimSensorOptions opt_;
  std::mt19937 rng_{1};
  std::normal_distribution<Scalar> n_{0, 1};
  Vector3 gyro_bias_ = Vector3::Zero(), acc_bias_ = Vector3::Zero();
  Vec<kNumActuated> q_bias_ = Vec<kNumActuated>::Zero();
  Matrix3 R_prev_ = Matrix3::Identity();
  Vector3 pdot_prev_ = Vector3::Zero();
  hardware::ImuReading true_imu_{};
  bool initialized_ = false;
};

/// The reference biped's sensors.
using SimSensors = SimSensorsT<MujocoBackend>;

}  // namespace spwbc::sim
