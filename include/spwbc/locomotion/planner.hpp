#pragma once
/// @file planner.hpp
/// The locomotion layer of one control tick (docs/locomotion.md, "Planner"): gait schedule
/// (gait.hpp) -> footholds (footstep.hpp) -> contact plan and reference trajectory of the
/// centroidal MPC (centroidal_mpc.hpp, solved every `mpc_every` ticks and at every contact change)
/// -> swing trajectories (swing.hpp) -> the WBC references of this tick: contact phase, body
/// reference (eq. 18), swing-foot references and contact wrenches f^mpc (eq. 19).
///
/// The reference trajectory of the MPC (P1) starts at the measured CoM and follows the commanded
/// velocity (ramped at `max_accel`) and yaw rate at the commanded height with zero roll and pitch:
///   yaw_k = yaw_0 + w t_k,  c_k = c_0 + Σ Rz(yaw) v dt,  ω_k = w e_z,  ċ_k = Rz(yaw_k) v.   (P1)
/// In a gait with flight phases (T_st < T/2) the reference height and vertical velocity follow the
/// gait's timeline instead of a constant height (P2, flightHeightReference): ballistic in flight,
/// a half-cosine reversal of the vertical velocity in stance, so that the reference's mean vertical
/// force over a stride is the weight and the MPC does not fight the flight it is told to make.
/// P3 (PlannerSettings::velocity_integral_gain, per gait, off by default): the ramp's target is
/// the command plus a correction that integrates the error between the command and the measured
/// CoM velocity while the ramp has reached its target, bounded in norm and decaying
/// while it does not integrate: a gait that settles below its command (the WBC does not realise
/// the rigid-body plan exactly) is brought to it.
///
/// MPC off the control thread (PlannerSettings::external_mpc): update() then never solves. When a
/// solve is due it posts the MPC problem (takeMpcRequest: the input and the tick it was measured
/// at); whoever solves it (a lower-priority thread, with its own CentroidalMpc configured as
/// `mpc`) hands the result back with publishMpcSolution, and the first update() after that reads
/// its references from it at the time elapsed since the measurement, tau = (tick - stamp) dt: a
/// solve that takes L ticks is L ticks old when it is used. reset() solves once on the calling
/// thread, so that the references are defined from the first tick. The request and the
/// trajectory are plain fixed-size structs; the three calls are not synchronised with each other:
/// across threads, make them under one lock or copy through your own mailbox.
#include "spwbc/locomotion/centroidal_mpc.hpp"
#include "spwbc/locomotion/footstep.hpp"
#include "spwbc/locomotion/gait.hpp"
#include "spwbc/locomotion/swing.hpp"
#include "spwbc/locomotion/wbc_interface.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace spwbc::locomotion {

/// Reference height z and vertical velocity ż of the CoM at cycle time t of a gait with flight
/// phases (P2). With T_f = T/2 − T_st the flight, v_0 = g T_f / 2 the lift-off speed of a
/// ballistic flight of T_f and a = v_0 T_st / π, the stance that starts at local time
/// τ = t mod T/2 = 0 (L1: a touchdown every T/2) and the flight after it follow
///   stance (τ < T_st):  z = h + a/2 − a sin(π τ / T_st),   ż = −v_0 cos(π τ / T_st)
///   flight:             z = h + a/2 + v_0 s − g s² / 2,      ż = v_0 − g s,   s = τ − T_st      (P2)
/// z and ż are continuous at touchdown and lift-off, the stance swings ±a/2 about h, and the
/// vertical impulse of a stance, m (2 v_0 + g T_st) = m g T/2, carries the weight over the stride.
/// Without flight (T_st ≥ T/2), before the timeline starts (t < 0: the start double support of
/// a gait begun from Stand) or for bad input: z = h, ż = 0.
struct HeightReference {
  Scalar z = 0.0, zdot = 0.0;
};
inline HeightReference flightHeightReference(const GaitTiming& g, Scalar t, Scalar h, Scalar gravity) {
  HeightReference r{h, 0.0};
  const Scalar half = 0.5 * g.period, tst = g.stance, tf = g.flight();
  if (!(tf > 0.0) || !(tst > 0.0) || !(gravity > 0.0) || !(t >= 0.0) || !std::isfinite(t) || !std::isfinite(half)) {
    return r;
  }
  const Scalar pi = std::numbers::pi_v<Scalar>;
  const Scalar v0 = 0.5 * gravity * tf, a = v0 * tst / pi;
  const Scalar tau = std::fmod(t, half);
  if (tau < tst) {
    r.z = h + 0.5 * a - a * std::sin(pi * tau / tst);
    r.zdot = -v0 * std::cos(pi * tau / tst);
  } else {
    const Scalar sf = tau - tst;
    r.z = h + 0.5 * a + v0 * sf - 0.5 * gravity * sf * sf;
    r.zdot = v0 - gravity * sf;
  }
  return r;
}

/// What the user commands (Fig. 5: gait type δ and speed v_b^cmd).
struct LocomotionCommand {
  Vector3 velocity = Vector3::Zero();  ///< planar velocity, body-yaw axes (z ignored)
  Scalar yaw_rate = 0.0;
  Scalar height = 0.85;                ///< CoM height above the ground
  bool automatic_gait = true;          ///< gait from the speed (selectGait), else `gait`
  GaitType gait = GaitType::Stand;
};

/// What the planner needs from the state estimate each tick.
struct LocomotionMeasurement {
  Matrix3 R = Matrix3::Identity();       ///< body (pelvis) orientation
  Vector3 p = Vector3::Zero();           ///< body origin, world
  Vector3 omega = Vector3::Zero();       ///< body angular velocity, world axes
  Vector3 pdot = Vector3::Zero();        ///< body origin velocity, world
  Vector3 sole[2] = {Vector3::Zero(), Vector3::Zero()};  ///< sole centres, world
  Scalar sole_yaw[2] = {0.0, 0.0};
  bool contact[2] = {true, true};        ///< measured contact flags
  bool contact_valid = false;            ///< use `contact` for the touchdown check
};

struct PlannerSettings {
  int mpc_every = 10;        ///< ticks between MPC solves (10 at 1 kHz: 100 Hz)
  Scalar max_accel = 0.8;    ///< ramp of the commanded velocity [m/s^2]
  Scalar max_yaw_accel = 2.0;
  Scalar freeze_phase = 0.85;  ///< the swing target is no longer moved after this swing phase
  Scalar stand_max_speed = 0.1;  ///< automatic gait: Stand only once the CoM is slower [m/s]
  /// Time constant of the first-order low-pass of the horizontal CoM velocity that the Stand
  /// decision compares with stand_max_speed [s]: stepping in place sways the CoM sideways by
  /// ±0.1 m/s at the gait frequency, which the raw velocity would read as "still moving" at every
  /// double support (the robot then steps on forever); 0.4 s passes 30 % of a 1.25 Hz sway.
  Scalar stand_speed_filter = 0.4;
  /// The MPC is solved outside update() (takeMpcRequest / publishMpcSolution, file comment).
  bool external_mpc = false;
  /// P2: in a gait with flight phases the reference height follows the flights (false: the
  /// constant commanded height of P1 in every gait).
  bool flight_height_reference = true;
  /// P3: integral action on the horizontal velocity error, per gait (index GaitType; 0 = off)
  /// [1/s]. The WBC does not realise the SRB's plan exactly (the legs' own momentum), so a gait
  /// can settle below its command (11 % below in a run measured in docs/locomotion.md); the
  /// correction removes that steady-state error. It integrates the command's error only while the
  /// ramp has reached its target (so a gain with k·|error|·dt above the ramp's step max_accel·dt
  /// keeps it shut). The gait is selected from the ramp minus the current gait's correction.
  std::array<Scalar, 4> velocity_integral_gain{0.0, 0.0, 0.0, 0.0};
  Scalar velocity_integral_limit = 0.3;  ///< bound on the correction's norm [m/s]
  /// Time constant [s] with which a correction decays while it does not integrate (the command
  /// ramps, or another gait runs).
  Scalar velocity_integral_decay = 0.5;
};

/// Status of one planner tick.
struct PlannerStatus {
  MpcStatus mpc = MpcStatus::NotSolved;  ///< status of the last MPC solve
  bool solved_this_tick = false;        ///< update() solved the MPC (never with external_mpc)
  bool input_valid = true;               ///< false: non-finite measurement (held the last one)
};

template <int N>
class LocomotionPlanner {
 public:
  GaitSchedule schedule;
  FootstepSettings footstep;
  SwingSettings swing_settings;
  PlannerSettings settings;
  CentroidalMpc<N> mpc;  ///< set mpc.model (e.g. srbModelFromTree) and mpc.settings first

  LocomotionPlanner() = default;
  LocomotionPlanner(const LocomotionPlanner&) = delete;
  LocomotionPlanner& operator=(const LocomotionPlanner&) = delete;

  /// Standing start at the measured state.
  void reset(const LocomotionMeasurement& m) {
    schedule.reset(GaitType::Stand);
    meas_ = m;
    v_f_.setZero();
    for (auto& c : v_i_) c.setZero();
    w_f_ = 0.0;
    com_vel_f_.setZero();
    tick_ = 0;
    tau_ = 0.0;
    for (int s = 0; s < 2; ++s) {
      swing_[std::size_t(s)].p0 = swing_[std::size_t(s)].p1 = m.sole[s];
      swing_[std::size_t(s)].yaw0 = swing_[std::size_t(s)].yaw1 = m.sole_yaw[s];
      was_contact_[std::size_t(s)] = true;
    }
    mpc.reset();
    status_ = PlannerStatus{};
    request_pending_ = mailbox_full_ = false;
    request_stamp_ = mailbox_stamp_ = 0;
    if (settings.external_mpc) {  // one solve here: references defined from the first tick
      buildMpcInput(footstepInput());
      status_.mpc = mpc.solve(input_);
    }
    active_ = mpc.trajectory();
  }

  /// External MPC: the problem posted by the last update() that found a solve due (true once per
  /// posted problem); `stamp` = the tick of its measurement, to give back to publishMpcSolution.
  bool takeMpcRequest(MpcInput<N>& in, long& stamp) {
    if (!request_pending_) return false;
    in = request_;
    stamp = request_stamp_;
    request_pending_ = false;
    return true;
  }
  /// External MPC: the solution of the problem taken with `stamp`; the next update() uses it.
  void publishMpcSolution(const MpcTrajectory<N>& solution, long stamp) {
    mailbox_ = solution;
    mailbox_stamp_ = stamp;
    mailbox_full_ = true;
  }

  /// One control tick of dt seconds: fills `out` (phase, body, swing feet, wrenches): a
  /// PlannerReferences (wbc_interface.hpp: writeReferences passes it on to the WBC) or any struct
  /// with those four members.
  template <class References>
  PlannerStatus update(Scalar dt, const LocomotionCommand& cmd, const LocomotionMeasurement& m, References& out) {
    status_.solved_this_tick = false;
    status_.input_valid = measurementFinite(m);
    if (status_.input_valid) meas_ = m;
    const Scalar h = dt > 0.0 && std::isfinite(dt) ? dt : 0.0;
    // command ramp towards the command plus the current gait's integral correction (P3)
    Vector3 vc = cmd.velocity.allFinite() ? Vector3(cmd.velocity.x(), cmd.velocity.y(), 0.0) : Vector3::Zero();
    updateVelocityIntegral(h, vc, status_.input_valid);
    const Vec<2> correction = v_i_[std::size_t(schedule.gait())];
    vc.template head<2>() += correction;
    const Vector3 dv = vc - v_f_;
    const Scalar dvn = dv.norm(), dvmax = settings.max_accel * h;
    v_f_ += dvn > dvmax ? Vector3(dv * (dvmax / dvn)) : dv;
    const Scalar wc = std::isfinite(cmd.yaw_rate) ? cmd.yaw_rate : 0.0;
    const Scalar dw = wc - w_f_, dwmax = settings.max_yaw_accel * h;
    w_f_ += dw > dwmax ? dwmax : (dw < -dwmax ? -dwmax : dw);
    height_ = std::isfinite(cmd.height) && cmd.height > 0.0 ? cmd.height : height_;
    // gait schedule (L1-L4); the automatic gait follows the ramped command, and Stand waits until
    // the CoM has slowed down (stopping from a run takes steps)
    // the gait follows the ramp without the current gait's correction: that correction never
    // takes its own gait up to the next
    const Scalar v_sel = (v_f_.template head<2>() - correction).norm();
    GaitType req = cmd.automatic_gait ? selectGait(v_sel, w_f_, schedule.requested(), schedule.settings) : cmd.gait;
    const Vector3 cv = comVelocity();
    const Scalar tf = settings.stand_speed_filter;
    com_vel_f_ += (tf > 0.0 ? h / (tf + h) : 1.0) * (Vec<2>(cv.x(), cv.y()) - com_vel_f_);
    if (req == GaitType::Stand && cmd.automatic_gait && com_vel_f_.norm() > settings.stand_max_speed) {
      req = GaitType::Walk;
    }
    schedule.update(h, req, meas_.contact_valid ? meas_.contact : nullptr);
    bool event = false;
    for (int s = 0; s < 2; ++s) {
      const auto ss = std::size_t(s);
      const bool c = schedule.inContact(s);
      if (was_contact_[ss] && !c) {  // lift-off: the swing starts at the last stance pose
        swing_[ss].p0 = meas_.sole[s];
        swing_[ss].yaw0 = meas_.sole_yaw[s];
      }
      event = event || c != was_contact_[ss];
      was_contact_[ss] = c;
    }
    // footholds of the swing feet (F1-F3), frozen late in the swing
    const FootstepInput fin = footstepInput();
    for (int s = 0; s < 2; ++s) {
      const auto ss = std::size_t(s);
      if (schedule.inContact(s)) continue;
      swing_[ss].duration = schedule.foot(s).duration;
      swing_[ss].settings = swing_settings;
      if (schedule.swingPhase(s) < settings.freeze_phase) {
        const Foothold f = planFoothold(s, fin, schedule.timeLeft(s), schedule.timing().stance, footstep);
        swing_[ss].p1 = f.p;
        swing_[ss].yaw1 = f.yaw;
      }
    }
    // MPC every mpc_every ticks and at contact changes
    tau_ += h;
    const bool due = tick_ % (settings.mpc_every > 0 ? settings.mpc_every : 1) == 0 || event ||
                     active_.status == MpcStatus::NotSolved;
    if (!settings.external_mpc) {
      if (due) {
        buildMpcInput(fin);
        status_.mpc = mpc.solve(input_);
        active_ = mpc.trajectory();
        status_.solved_this_tick = true;
        tau_ = 0.0;
      }
    } else {
      if (mailbox_full_) {  // a solution came back: its references, as old as its measurement
        active_ = mailbox_;
        status_.mpc = active_.status;
        tau_ = Scalar(tick_ - mailbox_stamp_) * h;
        mailbox_full_ = false;
      }
      if (due) {
        buildMpcInput(fin);
        request_ = input_;
        request_stamp_ = tick_;
        request_pending_ = true;
      }
    }
    ++tick_;
    // references of this tick
    out.phase = schedule.phase();
    out.body = active_.bodyReference(tau_);
    for (int s = 0; s < 2; ++s) {
      const auto ss = std::size_t(s);
      if (schedule.inContact(s)) {
        out.wrench[ss] = active_.wrenchAt(tau_, s);
        out.foot[ss] = wbc::FrameReference{};
        out.foot[ss].R = rotZ(meas_.sole_yaw[s]);
        out.foot[ss].p = meas_.sole[s];
      } else {
        out.wrench[ss] = Force::Zero();  // M8: no wrench in swing, whatever the MPC step says
        out.foot[ss] = swing_[ss].reference(schedule.foot(s).elapsed);
      }
    }
    return status_;
  }

  const PlannerStatus& status() const { return status_; }
  const MpcInput<N>& mpcInput() const { return input_; }
  const SwingTrajectory& swing(int side) const { return swing_[std::size_t(side != 0)]; }
  /// Ramped velocity command (body-yaw axes) and yaw rate the reference follows.
  const Vector3& filteredVelocity() const { return v_f_; }
  /// P3's velocity correction of gait g (body-yaw axes, x and y).
  const Vec<2>& velocityCorrection(GaitType g) const { return v_i_[std::size_t(g)]; }

 private:
  static bool measurementFinite(const LocomotionMeasurement& m) {
    return m.R.allFinite() && m.p.allFinite() && m.omega.allFinite() && m.pdot.allFinite() && m.sole[0].allFinite() &&
           m.sole[1].allFinite() && std::isfinite(m.sole_yaw[0]) && std::isfinite(m.sole_yaw[1]);
  }
  // P3: the current gait's correction integrates the error between the command and the CoM
  // velocity of the MPC's state (from the measured body; body-yaw axes) while the ramp has reached
  // its target (command + correction) and the measurement is valid; every other correction decays
  void updateVelocityIntegral(Scalar h, const Vector3& vc, bool measurement_valid) {
    const auto g = std::size_t(schedule.gait());
    const Scalar k = settings.velocity_integral_gain[g];
    const Scalar tc = settings.velocity_integral_decay;
    const Scalar decay = tc > 0.0 ? std::exp(-h / tc) : 0.0;
    const Vec<2> target = vc.template head<2>() + v_i_[g];
    const bool steady = (v_f_.template head<2>() - target).norm() < 1e-3;
    const bool on = measurement_valid && k > 0.0 && std::isfinite(k) && steady;
    for (std::size_t i = 0; i < v_i_.size(); ++i)
      if (i != g || !on) v_i_[i] *= decay;
    if (on) {
      const Vector3 v = rotZ(yaw()).transpose() * comVelocity();
      v_i_[g] += h * k * (vc.template head<2>() - v.template head<2>());  // the command's error, not the ramp's
      const Scalar n = v_i_[g].norm(), lim = settings.velocity_integral_limit;
      if (!std::isfinite(n) || !(n <= lim)) {
        if (lim > 0.0 && std::isfinite(n))
          v_i_[g] *= lim / n;
        else
          v_i_[g].setZero();  // a non-finite correction, or a bound <= 0 or NaN: no correction
      }
    }
  }
  Vector3 com() const { return meas_.p + meas_.R * mpc.model.com_in_body; }
  Vector3 comVelocity() const { return meas_.pdot + meas_.omega.cross(meas_.R * mpc.model.com_in_body); }
  Scalar yaw() const { return yawOf(meas_.R); }
  FootstepInput footstepInput() const {
    FootstepInput f;
    f.com = com();
    f.com_vel = comVelocity();
    f.yaw = yaw();
    f.height = height_;
    f.v_cmd = v_f_;
    f.yaw_rate_cmd = w_f_;
    return f;
  }
  // contact plan (L4 + F1-F3) and reference (P1) of the MPC
  void buildMpcInput(const FootstepInput& fin) {
    const Scalar dt = mpc.settings.dt;
    const Scalar yaw0 = fin.yaw;
    input_.x0 = mpcState(meas_.R, fin.com, meas_.omega, fin.com_vel, yaw0);
    const Scalar stance = schedule.timing().stance;
    Vector3 c = fin.com;
    for (int k = 0; k < N; ++k) {
      const auto kk = std::size_t(k);
      const Scalar tk = dt * k;
      for (int s = 0; s < 2; ++s) {
        const auto ss = std::size_t(s);
        const bool con = schedule.predictContact(s, tk);
        input_.contact[kk][ss] = con;
        const Scalar td = schedule.predictTouchdownTime(s, tk);
        if (con && schedule.inContact(s) && td <= 0.0) {
          input_.foot[kk][ss] = meas_.sole[s];
          input_.foot_yaw[kk][ss] = meas_.sole_yaw[s];
        } else if (con && !schedule.inContact(s) && td <= schedule.timeLeft(s) + 1e-9) {
          input_.foot[kk][ss] = swing_[ss].p1;  // the current swing's target
          input_.foot_yaw[kk][ss] = swing_[ss].yaw1;
        } else {
          const Foothold f = planFoothold(s, fin, td, stance, footstep);
          input_.foot[kk][ss] = f.p;
          input_.foot_yaw[kk][ss] = f.yaw;
        }
      }
      // P1 reference of x_{k+1}
      const Scalar t1 = dt * (k + 1);
      const Scalar yaw_mid = yaw0 + fin.yaw_rate_cmd * (t1 - 0.5 * dt), yaw1 = yaw0 + fin.yaw_rate_cmd * t1;
      c += rotZ(yaw_mid) * fin.v_cmd * dt;
      MpcState& xr = input_.x_ref[kk];
      xr.setZero();
      xr(2) = yaw1;
      xr.template segment<3>(3) << c.x(), c.y(), footstep.ground_height + height_;
      xr(8) = fin.yaw_rate_cmd;
      xr.template segment<3>(9) = rotZ(yaw1) * fin.v_cmd;
      xr(11) = 0.0;
      if (settings.flight_height_reference) {  // P2 (a no-op without flight phases)
        const HeightReference hz = flightHeightReference(schedule.timing(), schedule.cycleTime() + t1,
                                                         footstep.ground_height + height_, -mpc.model.gravity.z());
        xr(5) = hz.z;
        xr(11) = hz.zdot;
      }
    }
  }

  LocomotionMeasurement meas_;
  MpcInput<N> input_;
  MpcTrajectory<N> active_;   ///< the solution the references are read from
  MpcInput<N> request_;       ///< external MPC: the posted problem
  MpcTrajectory<N> mailbox_;  ///< external MPC: the solution handed back
  long request_stamp_ = 0, mailbox_stamp_ = 0;
  bool request_pending_ = false, mailbox_full_ = false;
  std::array<SwingTrajectory, 2> swing_{};
  std::array<bool, 2> was_contact_{{true, true}};
  Vector3 v_f_ = Vector3::Zero();
  /// P3's corrections per gait, body-yaw axes
  std::array<Vec<2>, 4> v_i_{Vec<2>::Zero(), Vec<2>::Zero(), Vec<2>::Zero(), Vec<2>::Zero()};
  Vec<2> com_vel_f_ = Vec<2>::Zero();  ///< low-passed horizontal CoM velocity (the Stand decision)
  Scalar w_f_ = 0.0, height_ = 0.85, tau_ = 0.0;
  long tick_ = 0;
  PlannerStatus status_;
};

}  // namespace spwbc::locomotion
