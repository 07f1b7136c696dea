#pragma once
/// @file mujoco_backend.hpp
/// MuJoCo 2.2.2 as the robot: a spwbc::hardware::RobotInterface on an MJCF that is either written
/// from the spwbc Model (tools/mjcf_writer.hpp: bodies and joints named after the Model, the loops
/// closed by stiff <connect> equalities, a "stand" keyframe) or the one a header was generated
/// from (spwbc_codegen; the description then names its `MujocoIndex`). Each actuated joint needs
/// exactly one torque motor (`<motor>`) on it, of any name, order, gain and gear, whose ctrlrange /
/// forcerange do not cut below the joint's effort limit; a "stand" keyframe is used if present
/// (else MuJoCo's qpos0).
///
///   MujocoBackendT<Robot>   Robot: a description with `using Tree`, `using Loops`,
///                           `static Model<Tree> model()` and optionally `using MujocoIndex`
///                           (MujocoBiped, MujocoHumanoid below).
///   MujocoBackend           = MujocoBackendT<MujocoBiped> (models/biped.xml, SPWBC_BIPED_MJCF)
///   MujocoHumanoidBackend   = MujocoBackendT<MujocoHumanoid> (models/humanoid.xml, SPWBC_HUMANOID_MJCF)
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
/// from the joint's own qpos / qvel, written to the joint's motor as d->ctrl = τ / (gain · gear), so
/// qfrc_actuator = τ on the joint's DoF.
///
/// read() (all in spwbc conventions, docs/conventions.md):
///   q_act, v_act   qpos / qvel of the actuated joints (sim::MujocoStateMap), Tree::actuated_v order;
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
/// than by free ball bodies: tests/mujoco asserts the MJCF's body and joint counts (nbody = NB + 1,
/// njnt = NB), which extra free bodies would break. See ballImpulse() / applyImpulse().
///
/// Not header-only spwbc code: it needs MuJoCo and allocates (mjData, the model); it is example /
/// test infrastructure, not part of include/.
#include <mujoco/mujoco.h>

#include <spwbc/hardware/drive.hpp>
#include <spwbc/hardware/robot_interface.hpp>
#include <spwbc/robots/biped_hardware.hpp>
#include <spwbc/robots/humanoid_loops.hpp>

#include "mujoco_state.hpp"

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

/// The reference robots as backend descriptions.
struct MujocoBiped {
  using Tree = robots::BipedTree;
  using Loops = robots::BipedLoops;
  static Model<Tree> model() { return robots::makeBipedModel(); }
};
struct MujocoHumanoid {
  using Tree = robots::HumanoidTree;
  using Loops = robots::HumanoidLoops;
  static Model<Tree> model() { return robots::makeHumanoidModel(); }
};

template <class Robot>
class MujocoBackendT {
 public:
  using Tree = typename Robot::Tree;
  using Loops = typename Robot::Loops;
  static constexpr int kNumActuated = Tree::NV_ACTUATED;
  static constexpr int NQ = Tree::NQ, NV = Tree::NV, NB = Tree::NB;
  static constexpr int kMaxPushes = 8;
  using Reading = hardware::RobotReadingT<kNumActuated>;
  using Command = hardware::JointCommandT<kNumActuated>;
  static_assert(Tree::kinds[0] == JointKind::FreeFlyer, "the backend expects a floating base (body 0)");

  /// Loads the MJCF at `path`, applies the options, resets to the "stand" keyframe; check ok().
  explicit MujocoBackendT(const std::string& path, const MujocoBackendOptions& options = {})
      : options_(options), control_dt_(options.control_dt) {
    char err[1024] = "";
    m_ = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
    if (!m_) {
      error_ = "mj_loadXML(" + path + "): " + err;
      return;
    }
    d_ = mj_makeData(m_);
    if constexpr (requires { typename Robot::MujocoIndex; }) {  // a header generated from this MJCF
      if (!map_.template initFromIndex<typename Robot::MujocoIndex>(m_, &error_)) return;
    } else if (!map_.init(m_, model_, &error_)) {
      return;
    }
    effort_ = hardware::actuatedLimits(model_).effort;
    for (int i = 0; i < kNumActuated; ++i) {
      const auto k = std::size_t(i);
      const int b = hardware::actuated_body<Tree>[k];
      act_qadr_[k] = map_.qposAdr(b);
      act_dadr_[k] = map_.dofAdr(b);
      if (!findMotor(i, map_.joint(b))) return;
    }
    if (m_->nu != kNumActuated) {
      error_ = "the MJCF has " + std::to_string(m_->nu) + " actuators, the robot actuates " +
               std::to_string(kNumActuated) + " joints (an actuator on a passive joint?)";
      return;
    }
    key_stand_ = mj_name2id(m_, mjOBJ_KEY, "stand");
    substeps_ = int(std::lround(control_dt_ / m_->opt.timestep));
    if (substeps_ < 1 || std::abs(substeps_ * m_->opt.timestep - control_dt_) > 1e-12) {
      error_ = "control_dt is not a multiple of the MJCF timestep";
      return;
    }
    ok_ = true;
    reset();
  }
  ~MujocoBackendT() {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }
  MujocoBackendT(const MujocoBackendT&) = delete;
  MujocoBackendT& operator=(const MujocoBackendT&) = delete;

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

  /// Back to the "stand" keyframe (MuJoCo's qpos0 if the MJCF has none) at t = 0: zero command
  /// (no torque), no pushes, no fault.
  void reset() {
    if (key_stand_ >= 0) mj_resetDataKeyframe(m_, d_, key_stand_);
    else mj_resetData(m_, d_);
    finishReset();
  }
  /// Resets to an arbitrary state in spwbc conventions (q: NQ, v: NV) at t = 0.
  void resetTo(const Vec<NQ>& q, const Vec<NV>& v) {
    mj_resetData(m_, d_);
    map_.toMujoco(q, v, d_);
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
      d_->ctrl[actuator_[k]] = tau_[i] * ctrl_per_torque_[k];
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
        p.body = map_.body(body);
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

  /// The whole true state in spwbc conventions (q: NQ, v: NV), passive joints included.
  void trueState(Vec<NQ>& q, Vec<NV>& v) const { map_.fromMujoco(d_, q, v); }

  /// Drive torques applied at the last substep (Tree::actuated_v order).
  const Vec<kNumActuated>& lastTorque() const { return tau_; }
  const Command& command() const { return cmd_; }
  const Vec<kNumActuated>& effortLimits() const { return effort_; }

  // Raw access (tests, logging, viewers).
  const mjModel* mjModelPtr() const { return m_; }
  mjModel* mjModelPtr() { return m_; }
  mjData* mjDataPtr() { return d_; }
  const mjData* mjDataPtr() const { return d_; }
  int mjBody(int body) const { return map_.body(body); }
  int qposAdr(int body) const { return map_.qposAdr(body); }
  int dofAdr(int body) const { return map_.dofAdr(body); }
  int actuatorId(int joint) const { return actuator_[std::size_t(joint)]; }
  const Model<Tree>& spwbcModel() const { return model_; }
  const MujocoStateMap<Tree>& stateMap() const { return map_; }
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
    // Ground truth: the free joint's segments of the true state (spwbc conventions).
    const int a = map_.qposAdr(0), dv = map_.dofAdr(0);
    const Quaternion quat = Quaternion(d_->qpos[a + 3], d_->qpos[a + 4], d_->qpos[a + 5], d_->qpos[a + 6]);
    const Matrix3 R = quat.normalized().toRotationMatrix();
    const Vector3 pdot(d_->qvel[dv], d_->qvel[dv + 1], d_->qvel[dv + 2]);
    const Vector3 omega(d_->qvel[dv + 3], d_->qvel[dv + 4], d_->qvel[dv + 5]);
    r.has_ground_truth = true;
    for (int k = 0; k < 3; ++k) r.base_pose[k] = d_->qpos[a + k];
    r.base_pose.template segment<4>(3) = quat.coeffs();  // x y z w
    r.base_twist.template head<3>() = omega;
    r.base_twist.template tail<3>() = R.transpose() * pdot;
    // IMU at the pelvis frame (mjOBJ_XBODY: body frame, not the inertial frame).
    mjtNum acc[6];
    mj_objectAcceleration(m_, d_, mjOBJ_XBODY, map_.body(0), acc, 1);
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

  const Model<Tree> model_ = Robot::model();
  MujocoStateMap<Tree> map_;
  MujocoBackendOptions options_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  bool ok_ = false;
  std::string error_;
  Scalar control_dt_;
  int substeps_ = 0;
  int key_stand_ = -1;
  /// The actuator of actuated joint i (MuJoCo joint `joint`): the one actuator whose transmission
  /// is that joint, whatever its name or order, and a torque motor (`<motor>`: no activation
  /// dynamics, fixed gain, no bias), so that ctrl = τ / (gain · gear) gives qfrc_actuator = τ;
  /// its ctrlrange / forcerange must not cut τ below the joint's effort limit.
  bool findMotor(int i, int joint) {
    const auto k = std::size_t(i);
    const char* jname = mj_id2name(m_, mjOBJ_JOINT, joint);
    const std::string jn = jname ? jname : std::to_string(joint);
    int found = -1;
    for (int a = 0; a < m_->nu; ++a) {
      if (m_->actuator_trntype[a] != mjTRN_JOINT || m_->actuator_trnid[2 * a] != joint) continue;
      if (found >= 0) {
        error_ = "two MuJoCo actuators drive joint " + jn;
        return false;
      }
      found = a;
    }
    if (found < 0) {
      error_ = "no MuJoCo actuator drives the actuated joint " + jn;
      return false;
    }
    const int a = found;
    const char* aname = mj_id2name(m_, mjOBJ_ACTUATOR, a);
    const std::string an = std::string("actuator ") + (aname ? aname : std::to_string(a)) + " on joint " + jn;
    if (m_->actuator_dyntype[a] != mjDYN_NONE || m_->actuator_gaintype[a] != mjGAIN_FIXED ||
        m_->actuator_biastype[a] != mjBIAS_NONE) {
      error_ = an + " is not a torque motor (<motor>: no dynamics, fixed gain, no bias)";
      return false;
    }
    const Scalar gain = m_->actuator_gainprm[a * mjNGAIN], gear = m_->actuator_gear[6 * a];
    if (!(std::abs(gain * gear) > 0)) {
      error_ = an + " has a zero gain or gear";
      return false;
    }
    const Scalar e = effort_[i], tol = 1e-9 * (1 + e);
    const Scalar* cr = m_->actuator_ctrlrange + 2 * a;
    const Scalar* fr = m_->actuator_forcerange + 2 * a;
    const Scalar ctrl_torque = std::min(std::abs(cr[0]), std::abs(cr[1])) * std::abs(gain * gear);
    const Scalar force_torque = std::min(std::abs(fr[0]), std::abs(fr[1])) * std::abs(gear);
    if ((m_->actuator_ctrllimited[a] && ctrl_torque < e - tol) || (m_->actuator_forcelimited[a] && force_torque < e - tol)) {
      error_ = an + ": its ctrlrange / forcerange limit the torque below the joint's effort limit";
      return false;
    }
    actuator_[k] = a;
    ctrl_per_torque_[k] = 1 / (gain * gear);
    return true;
  }
  std::array<int, kNumActuated> act_qadr_{}, act_dadr_{}, actuator_{};
  std::array<Scalar, kNumActuated> ctrl_per_torque_{};  // 1 / (gain · gear) of each motor
  Vec<kNumActuated> effort_ = Vec<kNumActuated>::Zero();
  Vec<kNumActuated> tau_ = Vec<kNumActuated>::Zero();
  Command cmd_{};
  Reading current_{}, delivered_{};
  bool has_delivered_ = false;
  ReadingFault fault_ = ReadingFault::None;
  int fault_joint_ = 0;
  std::array<Push, kMaxPushes> pushes_{};
};

/// The reference biped's backend (models/biped.xml).
using MujocoBackend = MujocoBackendT<MujocoBiped>;
/// The humanoid's backend (models/humanoid.xml).
using MujocoHumanoidBackend = MujocoBackendT<MujocoHumanoid>;

static_assert(hardware::RobotInterface<MujocoBackend>);
static_assert(hardware::RobotInterface<MujocoHumanoidBackend>);

}  // namespace spwbc::sim
