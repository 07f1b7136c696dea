#pragma once
/// @file mujoco_backend.hpp
/// MuJoCo 2.2.2 as the robot (issue 6): a spwbc::hardware::RobotInterface on the reference biped's
/// MJCF (models/biped.xml: motors on the 12 actuated joints only, the four ankle loops closed by
/// <connect> equalities, 4 contact spheres per foot, the "stand" keyframe).
///
///   spwbc::sim::MujocoBackend robot(SPWBC_SOURCE_DIR "/models/biped.xml");
///   if (!robot.ok()) { puts(robot.error().c_str()); return 1; }
///   for (;;) {
///     const RobotReading r = robot.read();   // state at robot.time()
///     robot.write(controller(r));           // held until the next write
///     robot.step();                         // one control period (1 ms) = 2 substeps of 0.5 ms
///   }
///
/// The drive law (spwbc/hardware/drive.hpp) runs at every substep, as a real drive's current loop
/// runs faster than the controller: τ = clamp(τ_ff + kp (q_des − q) + kd (v_des − v), ±effort)
/// from the joint's own qpos / qvel, written to d->ctrl (gear 1, ctrlrange = ±effort, so
/// qfrc_actuator = τ on the joint's DoF).
///
/// read() (all in spwbc conventions, docs/conventions.md):
///   q_act, v_act   qpos / qvel of the 12 actuated joints (looked up by name), Tree::actuated_v order;
///   imu            the pelvis frame (origin and axes): orientation, body-frame angular velocity,
///                  body-frame specific force (mj_objectAcceleration of the pelvis frame after
///                  mj_rnePostConstraint, which includes −g: +9.81 along world z at rest), evaluated
///                  at the current state with the last applied drive torques;
///   ground truth   base pose [p; x y z w] and twist [ω_body; v_body = Rᵀ ṗ] from the free joint.
///
/// Disturbances: the ball impacts of the paper (Fig. 7: a 2 kg ball at 5 m/s; Fig. 9: a 5 kg ball
/// dropped from a height h) are modelled as equivalent impulses J = (1 + e) m v (e: coefficient of
/// restitution, 0 = the ball stops on the robot, J = m v; v = sqrt(2 g h) for a dropped ball)
/// delivered by xfrc_applied as a constant force J / duration over a short contact time, rather
/// than by free ball bodies: tests/mujoco asserts the MJCF's body and joint counts (nbody = 22,
/// njnt = 21, nq = 39), which extra free bodies would break. See ballImpulse() / applyImpulse().
///
/// Not header-only spwbc code: it needs MuJoCo and allocates (mjData, the model); it is example /
/// test infrastructure, not part of include/.
#include <mujoco/mujoco.h>

#include <spwbc/hardware/drive.hpp>
#include <spwbc/hardware/robot_interface.hpp>
#include <spwbc/robots/biped.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace spwbc::sim {

/// Equivalent impulse [N·s] of a ball of mass m hitting at speed v (restitution e ∈ [0, 1]).
inline Scalar ballImpulse(Scalar mass, Scalar speed, Scalar restitution = 0) { return (1 + restitution) * mass * speed; }
/// Impact speed of a ball dropped from height h (free fall, no drag): sqrt(2 g h).
inline Scalar dropSpeed(Scalar height, Scalar g = 9.81) { return std::sqrt(2 * g * height); }

/// Fault injection of read() (tests of the safe mode in the loop).
enum class ReadingFault {
  None,
  Freeze,    ///< read() keeps returning the last reading (time stamp frozen: stale)
  NaNJoint,  ///< q_act[fault_joint] = NaN
};

/// Options of MujocoBackend.
struct MujocoBackendOptions {
  Scalar control_dt = 0.001;  ///< control period [s], a multiple of the MJCF timestep (0.5 ms)
};

class MujocoBackend {
 public:
  using Tree = robots::BipedTree;
  static constexpr int kNumActuated = Tree::NV_ACTUATED;
  static constexpr int NQ = Tree::NQ, NV = Tree::NV, NB = Tree::NB;
  static constexpr int kMaxPushes = 8;
  using Reading = hardware::RobotReading;
  using Command = hardware::JointCommand;

  /// Loads the MJCF at `path`, applies the options, resets to the "stand" keyframe; check ok().
  explicit MujocoBackend(const std::string& path, const MujocoBackendOptions& options = {})
      : options_(options), control_dt_(options.control_dt) {
    char err[1024] = "";
    m_ = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
    if (!m_) {
      error_ = "mj_loadXML(" + path + "): " + err;
      return;
    }
    d_ = mj_makeData(m_);
    if (m_->nq != NQ || m_->nv != NV || m_->nu != kNumActuated) {
      error_ = "the MJCF is not the reference biped (nq, nv, nu)";
      return;
    }
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      body_[b] = mj_name2id(m_, mjOBJ_BODY, model_.names[b]);
      const int j = mj_name2id(m_, mjOBJ_JOINT, model_.names[b]);
      if (body_[b] < 0 || j < 0) {
        error_ = std::string("no MuJoCo body/joint named ") + model_.names[b];
        return;
      }
      qadr_[b] = m_->jnt_qposadr[j];
      dadr_[b] = m_->jnt_dofadr[j];
    }
    for (int i = 0; i < kNumActuated; ++i) {
      const auto k = std::size_t(i);
      const int b = hardware::actuated_body<Tree>[k];
      act_qadr_[k] = qadr_[std::size_t(b)];
      act_dadr_[k] = dadr_[std::size_t(b)];
      actuator_[k] = mj_name2id(m_, mjOBJ_ACTUATOR, model_.names[std::size_t(b)]);
      if (actuator_[k] < 0) {
        error_ = std::string("no MuJoCo actuator named ") + model_.names[std::size_t(b)];
        return;
      }
    }
    effort_ = hardware::actuatedLimits(model_).effort;
    key_stand_ = mj_name2id(m_, mjOBJ_KEY, "stand");
    substeps_ = int(std::lround(control_dt_ / m_->opt.timestep));
    if (key_stand_ < 0 || substeps_ < 1 || std::abs(substeps_ * m_->opt.timestep - control_dt_) > 1e-12) {
      error_ = "no \"stand\" keyframe, or control_dt is not a multiple of the MJCF timestep";
      return;
    }
    ok_ = true;
    reset();
  }
  ~MujocoBackend() {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }
  MujocoBackend(const MujocoBackend&) = delete;
  MujocoBackend& operator=(const MujocoBackend&) = delete;

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

  /// Back to the "stand" keyframe at t = 0: zero command (no torque), no pushes, no fault.
  void reset() {
    mj_resetDataKeyframe(m_, d_, key_stand_);
    finishReset();
  }
  /// Resets to an arbitrary state in spwbc conventions (q: 39, v: 34) at t = 0.
  void resetTo(const Vec<NQ>& q, const Vec<NV>& v) {
    mj_resetData(m_, d_);
    setState(q, v);
    finishReset();
  }

  // --- RobotInterface -------------------------------------------------------------------------
  Reading read() {
    if (fault_ == ReadingFault::Freeze && has_delivered_) return delivered_;
    Reading r = current_;
    if (fault_ == ReadingFault::NaNJoint) r.q_act[fault_joint_] = std::nan("");
    delivered_ = r;
    has_delivered_ = true;
    return r;
  }
  void write(const Command& cmd) { cmd_ = cmd; }
  Scalar period() const { return control_dt_; }

  // --- Simulation -------------------------------------------------------------------------------
  /// One control period: substeps() MuJoCo steps, each applying the drive law and the pushes.
  void step() {
    for (int s = 0; s < substeps_; ++s) substep();
    refreshReading();
  }
  /// One MuJoCo step (timestep): kinematics (mj_step1), drive law → d->ctrl, pushes →
  /// d->xfrc_applied, then mj_step2 (actuation, constraints, Euler integration). After it, the
  /// reading is not refreshed (step() does that once per control period).
  void substep() {
    mj_step1(m_, d_);
    for (int i = 0; i < kNumActuated; ++i) {
      const auto k = std::size_t(i);
      tau_[i] = hardware::driveTorque(cmd_.q_des[i], cmd_.v_des[i], cmd_.tau_ff[i], cmd_.kp[i], cmd_.kd[i],
                                      d_->qpos[act_qadr_[k]], d_->qvel[act_dadr_[k]], effort_[i]);
      d_->ctrl[actuator_[k]] = tau_[i];
    }
    applyPushes();
    mj_step2(m_, d_);
  }
  int substeps() const { return substeps_; }
  Scalar time() const { return d_->time; }

  /// Pushes the body `body` (spwbc body index) with a constant world-frame force for `duration`
  /// seconds from now, applied at `point` (body frame; default: the body's CoM). Returns false if
  /// all kMaxPushes slots are busy or the body index is invalid. Active pushes add up.
  bool applyForce(int body, const Vector3& force_world, Scalar duration, const Vector3* point_body = nullptr) {
    if (body < 0 || body >= NB || !(duration > 0) || !force_world.allFinite()) return false;
    for (Push& p : pushes_)
      if (!p.active) {
        p = Push{};
        p.active = true;
        p.body = body_[std::size_t(body)];
        p.force = force_world;
        p.at_com = point_body == nullptr;
        if (point_body) p.point = *point_body;
        // Substeps whose start time lies in [t0, t0 + duration): half-timestep guards against rounding.
        p.t0 = d_->time - 0.5 * m_->opt.timestep;
        p.t1 = d_->time + duration - 0.5 * m_->opt.timestep;
        return true;
      }
    return false;
  }
  /// An impulse [N·s] (world frame) spread evenly over `duration` (rounded to whole substeps).
  bool applyImpulse(int body, const Vector3& impulse_world, Scalar duration = 0.01,
                    const Vector3* point_body = nullptr) {
    const Scalar n = std::max(Scalar(1), std::round(duration / m_->opt.timestep));
    return applyForce(body, impulse_world / (n * m_->opt.timestep), n * m_->opt.timestep, point_body);
  }
  void clearPushes() {
    for (Push& p : pushes_) p.active = false;
    mju_zero(d_->xfrc_applied, 6 * m_->nbody);
  }

  /// Fault injection for read(); `joint` for NaNJoint (Tree::actuated_v order).
  void setReadingFault(ReadingFault f, int joint = 0) {
    fault_ = f;
    fault_joint_ = joint < 0 || joint >= kNumActuated ? 0 : joint;
  }

  /// The whole true state in spwbc conventions (q: 39, v: 34), passive joints included.
  void trueState(Vec<NQ>& q, Vec<NV>& v) const {
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int iq = Tree::idx_q[b], iv = Tree::idx_v[b], a = qadr_[b], dv = dadr_[b];
      switch (Tree::kinds[b]) {
        case JointKind::Revolute:
          q[iq] = d_->qpos[a];
          v[iv] = d_->qvel[dv];
          break;
        case JointKind::Spherical:
          for (int k = 0; k < 3; ++k) q[iq + k] = d_->qpos[a + 1 + k];
          q[iq + 3] = d_->qpos[a];
          for (int k = 0; k < 3; ++k) v[iv + k] = d_->qvel[dv + k];
          break;
        case JointKind::FreeFlyer: {
          for (int k = 0; k < 3; ++k) q[iq + k] = d_->qpos[a + k];
          for (int k = 0; k < 3; ++k) q[iq + 3 + k] = d_->qpos[a + 4 + k];
          q[iq + 6] = d_->qpos[a + 3];
          const Matrix3 R = Quaternion(d_->qpos[a + 3], d_->qpos[a + 4], d_->qpos[a + 5], d_->qpos[a + 6])
                                .normalized()
                                .toRotationMatrix();
          const Vector3 pdot(d_->qvel[dv], d_->qvel[dv + 1], d_->qvel[dv + 2]);
          for (int k = 0; k < 3; ++k) v[iv + k] = d_->qvel[dv + 3 + k];
          v.template segment<3>(iv + 3) = R.transpose() * pdot;
          break;
        }
        case JointKind::Fixed: break;
      }
    }
  }

  /// Drive torques applied at the last substep (Tree::actuated_v order).
  const Vec<kNumActuated>& lastTorque() const { return tau_; }
  const Command& command() const { return cmd_; }
  const Vec<kNumActuated>& effortLimits() const { return effort_; }

  // Raw access (tests, logging, viewers).
  const mjModel* mjModelPtr() const { return m_; }
  mjModel* mjModelPtr() { return m_; }
  mjData* mjDataPtr() { return d_; }
  const mjData* mjDataPtr() const { return d_; }
  int mjBody(int body) const { return body_[std::size_t(body)]; }
  int qposAdr(int body) const { return qadr_[std::size_t(body)]; }
  int dofAdr(int body) const { return dadr_[std::size_t(body)]; }
  int actuatorId(int joint) const { return actuator_[std::size_t(joint)]; }
  const robots::BipedModel& spwbcModel() const { return model_; }
  const MujocoBackendOptions& options() const { return options_; }

  /// Recomputes the derived quantities (mj_forward, mj_rnePostConstraint) and the reading from
  /// the current qpos / qvel (after changing d->qpos / qvel by hand).
  void refreshReading() {
    mj_forward(m_, d_);
    mj_rnePostConstraint(m_, d_);
    Reading& r = current_;
    r.time = d_->time;
    for (int i = 0; i < kNumActuated; ++i) {
      r.q_act[i] = d_->qpos[act_qadr_[std::size_t(i)]];
      r.v_act[i] = d_->qvel[act_dadr_[std::size_t(i)]];
    }
    const int a = qadr_[0], dv = dadr_[0];
    const Quaternion quat = Quaternion(d_->qpos[a + 3], d_->qpos[a + 4], d_->qpos[a + 5], d_->qpos[a + 6]);
    const Matrix3 R = quat.normalized().toRotationMatrix();
    r.has_ground_truth = true;
    for (int k = 0; k < 3; ++k) r.base_pose[k] = d_->qpos[a + k];
    r.base_pose.segment<4>(3) = quat.coeffs();  // x y z w
    const Vector3 pdot(d_->qvel[dv], d_->qvel[dv + 1], d_->qvel[dv + 2]);
    const Vector3 omega(d_->qvel[dv + 3], d_->qvel[dv + 4], d_->qvel[dv + 5]);
    r.base_twist.head<3>() = omega;
    r.base_twist.tail<3>() = R.transpose() * pdot;
    // IMU at the pelvis frame (mjOBJ_XBODY: body frame, not the inertial frame).
    mjtNum acc[6];
    mj_objectAcceleration(m_, d_, mjOBJ_XBODY, body_[0], acc, 1);
    r.imu.quat = quat;
    r.imu.gyro = omega;
    r.imu.acc = Vector3(acc[3], acc[4], acc[5]);
  }

 private:
  struct Push {
    bool active = false;
    bool at_com = true;
    int body = -1;  // MuJoCo body id
    Vector3 force = Vector3::Zero(), point = Vector3::Zero();
    Scalar t0 = 0, t1 = 0;
  };

  void finishReset() {
    cmd_ = Command{};
    tau_.setZero();
    mju_zero(d_->ctrl, m_->nu);
    clearPushes();
    fault_ = ReadingFault::None;
    has_delivered_ = false;
    refreshReading();
  }

  void setState(const Vec<NQ>& q, const Vec<NV>& v) {
    for (int i = 0; i < NB; ++i) {
      const auto b = std::size_t(i);
      const int iq = Tree::idx_q[b], iv = Tree::idx_v[b], a = qadr_[b], dv = dadr_[b];
      switch (Tree::kinds[b]) {
        case JointKind::Revolute:
          d_->qpos[a] = q[iq];
          d_->qvel[dv] = v[iv];
          break;
        case JointKind::Spherical:
          d_->qpos[a] = q[iq + 3];
          for (int k = 0; k < 3; ++k) d_->qpos[a + 1 + k] = q[iq + k];
          for (int k = 0; k < 3; ++k) d_->qvel[dv + k] = v[iv + k];
          break;
        case JointKind::FreeFlyer: {
          for (int k = 0; k < 3; ++k) d_->qpos[a + k] = q[iq + k];
          d_->qpos[a + 3] = q[iq + 6];
          for (int k = 0; k < 3; ++k) d_->qpos[a + 4 + k] = q[iq + 3 + k];
          const Matrix3 R = Quaternion(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]).normalized().toRotationMatrix();
          const Vector3 pdot = R * v.template segment<3>(iv + 3);
          for (int k = 0; k < 3; ++k) d_->qvel[dv + k] = pdot[k];
          for (int k = 0; k < 3; ++k) d_->qvel[dv + 3 + k] = v[iv + k];
          break;
        }
        case JointKind::Fixed: break;
      }
    }
  }

  void applyPushes() {
    for (const Push& p : pushes_)
      if (p.body >= 0) mju_zero(d_->xfrc_applied + 6 * p.body, 6);
    const Scalar t = d_->time;
    for (Push& p : pushes_) {
      if (!p.active) continue;
      if (t >= p.t1) {
        p.active = false;
        continue;
      }
      if (t < p.t0) continue;
      mjtNum* f = d_->xfrc_applied + 6 * p.body;
      for (int k = 0; k < 3; ++k) f[k] += p.force[k];
      if (!p.at_com) {  // torque about the CoM (xipos) of the force applied at the point
        const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d_->xmat + 9 * p.body);
        const Eigen::Map<const Vector3> origin(d_->xpos + 3 * p.body), com(d_->xipos + 3 * p.body);
        const Vector3 arm = origin + R * p.point - com;
        const Vector3 n = arm.cross(p.force);
        for (int k = 0; k < 3; ++k) f[3 + k] += n[k];
      }
    }
  }

  const robots::BipedModel model_ = robots::makeBipedModel();
  MujocoBackendOptions options_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  bool ok_ = false;
  std::string error_;
  Scalar control_dt_;
  int substeps_ = 0;
  int key_stand_ = -1;
  std::array<int, NB> body_{}, qadr_{}, dadr_{};
  std::array<int, kNumActuated> act_qadr_{}, act_dadr_{}, actuator_{};
  Vec<kNumActuated> effort_ = Vec<kNumActuated>::Zero();
  Vec<kNumActuated> tau_ = Vec<kNumActuated>::Zero();
  Command cmd_{};
  Reading current_{}, delivered_{};
  bool has_delivered_ = false;
  ReadingFault fault_ = ReadingFault::None;
  int fault_joint_ = 0;
  std::array<Push, kMaxPushes> pushes_{};
};

static_assert(hardware::RobotInterface<MujocoBackend>);

}  // namespace spwbc::sim
