/// @file biped_sim.cpp
/// A reference robot (the biped, or the humanoid: --robot) in MuJoCo under RD-WBC, FD-WBC or DMC
/// (Sec. V of the paper), all three from the one controller template wbc::Wbc:
/// standing from the bent-knee stance, a body sway (±3 cm in y, 0.5 Hz) and a squat (±3 cm in z,
/// 0.5 Hz) tracked through eq. 18's PD law, then the paper's disturbances as equivalent impulses
/// (mujoco_backend.hpp): a 2 kg ball at 5 m/s from the sagittal and from the coronal side
/// (Fig. 7) and a 5 kg ball released from a fixed height, 20 times (Fig. 9). Prints a summary and
/// writes CSV logs (scripts/plot_sim.py turns them into the plots of docs/simulation.md).
/// --walk replaces that scenario by locomotion: the planner of include/spwbc/locomotion/ (gait
/// schedule, centroidal MPC, swing trajectories) makes every tick's references, and the swing
/// leg's drives track SPIK joint references of the swing trajectory (--swing-pd;
/// docs/locomotion.md); --compute-delay emulates a slower computer (docs/simulation.md);
/// --mpc-latency L takes the MPC off the control tick (the planner's external MPC): each solve is
/// made as a lower-priority thread would, and its solution is used L ticks after its measurement.
///
///   biped_sim [--robot biped|humanoid] [--controller rd|fd|dmc] [--duration S] [--out DIR]
///             [--no-disturbances] [--quick] [--drop-height M] [--walk] [--compute-delay F] ...
///             [--render DIR [--render-fps F]]   (--help lists every option)
///
/// --render writes headless frames of the run (render.hpp: MuJoCo's renderer on EGL, a camera
/// tracking the pelvis) to DIR; /usr/bin/python3 scripts/frames_to_gif.py DIR out.gif makes a GIF.
///
/// Exit code: 0 the robot stayed up, 1 it fell, 2 set-up error, 3 (--walk) it did not keep the
/// commanded speed.
///
/// The loop (1 kHz): backend.read() → SafetySupervisor (reading checks) → updateState
/// (actuated joints from the reading, passive joints by the loop forward solvers, base from
/// ground truth) → references → controller tick → JointCommand → backend.write + step.
/// Everything the loop touches is allocated at start-up (logs reserved up front).
#include <mujoco_backend.hpp>
#include <sim_controllers.hpp>
#include <sim_robots.hpp>
#include <sim_sensors.hpp>
#include <render.hpp>

#include <spwbc/estimation/estimation.hpp>
#include <spwbc/algorithms/bias_acceleration.hpp>
#include <spwbc/algorithms/jacobian.hpp>
#include <spwbc/hardware/hardware.hpp>
#include <spwbc/locomotion/planner.hpp>
#include <spwbc/locomotion/srb_model.hpp>
#include <spwbc/locomotion/swing_spik.hpp>
#include <spwbc/locomotion/wbc_interface.hpp>
#include <spwbc/wbc/hold_references.hpp>
#include <spwbc/wbc/support_frame.hpp>
#include <spwbc/wbc/serial_model.hpp>

#include "../percentile.hpp"
#include "../state_record.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <sys/stat.h>
#include <vector>

using namespace spwbc;

namespace {

constexpr Scalar kG = 9.81;
constexpr Scalar kPi = std::numbers::pi;

// ----------------------------------------------------------------------------------------------
// Options and the schedule.

struct Options {
  std::string robot = "biped";
  std::string controller = "rd";
  std::string out_dir;  // empty: no CSV
  std::string render_dir;   // --render DIR: headless frames (render.hpp), DIR/frame_NNNNN.ppm
  Scalar render_fps = 25;   // --render-fps F: frames per simulated second
  std::string record;   // empty: no recording of the controller inputs
  Scalar duration = -1;  // < 0: the whole schedule
  bool disturbances = true;
  bool quick = false;
  bool hqp_active_set = false;  // --hqp-active-set: the HQP without its hot start
  bool ground_truth = false;  // run the controllers on the simulator's base state instead of the EKF's
  bool world_reference = false;  // hold the pelvis reference fixed in the world instead of over the feet
  Scalar body_gains[4] = {60, 15, 150, 25};  // kp_lin, kd_lin, kp_ang, kd_ang of eq. 18
  Scalar floor_friction = 1.0;  // MuJoCo's sliding friction of the floor and soles (the controllers assume 0.6)
  Scalar drop_height = 0.3;  // [m] (Fig. 9's ball: 5 kg; 0.3 m → 12.1 N s, see docs/simulation.md)
  // Locomotion (--walk): the planner of include/spwbc/locomotion/ feeds the controller.
  bool walk = false;
  Scalar walk_speed = -1;  // < 0: the speed profile walk → fast walk → run → stand (Table II)
  Scalar yaw_rate = 0;     // [rad/s] commanded with a fixed --walk-speed
  Scalar swing_gains[4] = {400, 40, 200, 30};  // kp_lin, kd_lin, kp_ang, kd_ang of the swing-foot task
  Scalar walk_height_offset = -0.04;  // [m] CoM height command relative to the start pose (docs/locomotion.md)
  Scalar wrench_weight = -1;      // weight of the contact-wrench task (< 0: the task's default)
  Scalar speed_tolerance = 0.3;  // --walk: a segment's mean speed within this fraction of its command (exit code 3)
  Scalar run_velocity_integral = 0.6;  // --walk: P3's gain in the run [1/s] (0: off)
  Scalar run_wrench_weight = 0.2;  // --walk: that weight while the gait has flight phases (< 0: as in the other gaits)
  Scalar loop_force_weight = -1;  // weight of the loop-force minimisation (< 0: the task's default)
  Scalar lift_height = 0.042;     // [m] swing apex (h of S2; the library's default is 0.08; docs/locomotion.md)
  Scalar walk_timing[2] = {-1, -1};  // walk gait period, stance [s] (< 0: GaitSettings' default)
  Scalar compute_delay = 0;       // > 0: each tick's command takes effect after its measured tick time × this factor
  int mpc_latency = 0;            // > 0: the MPC solved off the control tick, its solution used this many ticks later
  bool constant_height = false;   // the MPC's reference height constant in every gait (P1 only, no P2)
  Scalar contact_height = 0;      // [m] > 0: a swing sole lower than this counts as touched down (0: schedule only)
  Scalar swing_pd[2] = {300, 10};  // drive PD of the swing leg on SPIK references of the swing trajectory (0: off)
  Scalar roll_gate = 0.6;          // [rad/s] > 0: a stance sole turning faster is not a fixed contact point (0: off)
  Scalar ground_prior = 1e-2;      // [m] σ of the estimator's flat-ground prior (0: off)
  bool check_estimate = false;     // exit code 4 if the estimate's errors exceed the bounds of docs/estimation.md
};

/// The commanded forward speed of --walk: piecewise constant segments (the planner ramps them at
/// 0.8 m/s²). The profile accelerates through the three gaits of the gait table (docs/locomotion.md)
/// and stops; --walk-speed V holds V after a second of standing.
struct WalkSegment {
  Scalar t_end, speed, yaw_rate;
};
std::vector<WalkSegment> walkSegments(const Options& o) {
  if (o.walk_speed >= 0) return {{1.0, 0, 0}, {o.duration > 0 ? o.duration : 10.0, o.walk_speed, o.yaw_rate}};
  if (o.quick) return {{0.5, 0, 0}, {4.0, 0.5, 0}};
  return {{1.0, 0, 0}, {6.0, 0.5, 0}, {11.0, 0.9, 0}, {16.0, 1.6, 0}, {21.0, 0, 0}};
}

enum class EventKind { Sagittal, Coronal, Drop };
const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::Sagittal: return "sagittal";
    case EventKind::Coronal: return "coronal";
    case EventKind::Drop: return "drop";
  }
  return "?";
}

struct Event {
  EventKind kind;
  Scalar t;          // [s]
  Vector3 impulse;   // world [N s]
  Vector3 point;     // pelvis-body frame
  bool at_com;       // push at the body's CoM (point ignored)
};

struct Schedule {
  Scalar settle_end = 1.0;               // stand still
  Scalar sway_begin = 1.0, sway_end = 5.0;   // ±3 cm in y at 0.5 Hz (2 periods)
  Scalar squat_begin = 5.0, squat_end = 9.0; // ±3 cm in z at 0.5 Hz (2 periods)
  Scalar amplitude = 0.03, frequency = 0.5;
  std::vector<Event> events;
  Scalar end = 0;
};

// Fig. 7's ball: 2 kg at 5 m/s (10 N s); Fig. 9's: 5 kg released from drop_height (pendulum-like:
// it hits the back of the torso horizontally at sqrt(2 g h), pushing the robot forward).
constexpr Scalar kPushMass = 2.0, kPushSpeed = 5.0, kDropMass = 5.0;
constexpr int kDrops = 20;
constexpr Scalar kDropRecovery = 3.0;                 // [s] between drops
const Vector3 kDropPoint(0.0, 0.0, 0.45);             // on the torso (its CoM is 0.25 m above the pelvis)

Schedule makeSchedule(const Options& o) {
  Schedule s;
  if (o.walk) {  // no sway, squat or disturbance: the planner makes the references
    s.settle_end = s.sway_begin = s.sway_end = s.squat_begin = s.squat_end = 0;
    s.end = walkSegments(o).back().t_end;
  } else if (o.quick) {
    s.settle_end = 0.5;
    s.sway_begin = 0.5;
    s.sway_end = 2.5;  // one period
    s.squat_begin = s.squat_end = 2.5;
    s.end = 4.0;
    if (o.disturbances)
      s.events.push_back({EventKind::Sagittal, 2.5, Vector3(sim::ballImpulse(kPushMass, kPushSpeed), 0, 0),
                          Vector3::Zero(), true});
  } else {
    Scalar t = 10.0;
    if (o.disturbances) {
      s.events.push_back({EventKind::Sagittal, t, Vector3(sim::ballImpulse(kPushMass, kPushSpeed), 0, 0),
                          Vector3::Zero(), true});
      t += 3.0;
      s.events.push_back({EventKind::Coronal, t, Vector3(0, sim::ballImpulse(kPushMass, kPushSpeed), 0),
                          Vector3::Zero(), true});
      t += 3.0;
      const Scalar J = sim::ballImpulse(kDropMass, sim::dropSpeed(o.drop_height, kG));
      for (int k = 0; k < kDrops; ++k, t += kDropRecovery)
        s.events.push_back({EventKind::Drop, t, Vector3(J, 0, 0), kDropPoint, false});
    }
    s.end = t;
  }
  if (o.duration > 0) s.end = o.duration;
  return s;
}

/// Smooth window: 0 before a, 1 after a + r, quintic smoothstep in between; value, d/dt, d²/dt².
void smoothstep(Scalar t, Scalar a, Scalar r, Scalar& w, Scalar& dw, Scalar& ddw) {
  const Scalar x = (t - a) / r;
  if (x <= 0 || x >= 1) {
    w = x <= 0 ? 0 : 1;
    dw = ddw = 0;
    return;
  }
  w = x * x * x * (10 - 15 * x + 6 * x * x);
  dw = 30 * x * x * (1 - x) * (1 - x) / r;
  ddw = 60 * x * (1 - x) * (1 - 2 * x) / (r * r);
}

/// A sin(ω (t − t0)) on [t0, t1] faded in over the first and out over the last 0.5 s:
/// position, velocity, acceleration (analytic).
void fadedSine(Scalar t, Scalar t0, Scalar t1, Scalar A, Scalar f, Scalar& y, Scalar& dy, Scalar& ddy) {
  y = dy = ddy = 0;
  if (!(t > t0 && t < t1)) return;
  const Scalar ramp = 0.5;
  Scalar a, da, dda, b, db, ddb;
  smoothstep(t, t0, ramp, a, da, dda);
  smoothstep(t, t1 - ramp, ramp, b, db, ddb);
  const Scalar w = a * (1 - b), dw = da * (1 - b) - a * db, ddw = dda * (1 - b) - 2 * da * db - a * ddb;
  const Scalar om = 2 * kPi * f, ph = om * (t - t0);
  const Scalar s = A * std::sin(ph), ds = A * om * std::cos(ph), dds = -A * om * om * std::sin(ph);
  y = w * s;
  dy = dw * s + w * ds;
  ddy = ddw * s + 2 * dw * ds + w * dds;
}

// ----------------------------------------------------------------------------------------------
// Logs (preallocated).

constexpr int kMaxAct = 32;

/// The MuJoCo backend of each robot.
template <class R>
struct BackendOf;
template <>
struct BackendOf<sim::bipedRobot> {
  using type = sim::MujocoBackend;
};
template <>
struct BackendOf<sim::humanoidRobot> {
  using type = sim::MujocoHumanoidBackend;
};

struct LogRow {
  float t;
  float p[3], p_ref[3];
  float roll, pitch, yaw;
  float vel[3];            // pelvis linear velocity, world [m/s]
  float tau_wbc[kMaxAct];      // the solution's motor torques before clamping (tau_unclamped)
  float tau_applied[kMaxAct];  // drive torques at the last substep (clamped to the limits)
  float tau_serial[kMaxAct];   // DMC: serial torques of the loop-driven joints (ankle pitch / roll, knees)
  float tick_us;           // controller tick wall time
  float vmax_act;          // max |v| over the actuated joints (reading) [rad/s]
  float foot[2][3];        // foot (ankle-roll body) origins, world [m] (MuJoCo)
  float force[2][3];       // the controller's contact forces per foot, world [N]
  float force_ref[2][3];   // their references (the MPC's f^mpc with --walk), world [N]
  float com_vel[3];        // whole-body CoM velocity Jcom v from the controller's state, world [m/s]
  float min_lambda_c;      // smallest friction-pyramid coefficient of the DS solution [N]
  int status, qp_status, fallback, motor_limit_exceeded, qp_iterations, safe_mode, event;
  int mode;                // contact mode of the tick (wbc::ContactPhase: DS 0, LS 1, RS 2, NS 3)
  float v_cmd;             // --walk: the planner's ramped forward speed command [m/s]
  float sole[2][3], sole_ref[2][3];  // sole centres (controller's state) and their references, world [m]
  float ankle[2][4];       // per ankle pitch joint: q, q̇ (true state) and their references [rad, rad/s]
};

struct EventResult {
  Event ev;
  Scalar pitch0 = 0;          // pitch just before the impact
  Scalar max_pitch_dev = 0;   // max |pitch − pitch0| until the next event [rad]
  Scalar max_vx = 0;          // max forward speed (world x) [m/s]
  Scalar max_vy = 0;          // max |lateral speed| [m/s]
  Scalar max_tick_us = 0;     // max controller tick in the window
  bool fell = false;
};

using examples::percentile;

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* what) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs %s\n", a.c_str(), what);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--controller") o.controller = next("rd|fd|dmc");
    else if (a == "--robot") o.robot = next("biped|humanoid");
    else if (a == "--duration") o.duration = std::atof(next("seconds"));
    else if (a == "--out") o.out_dir = next("a directory");
    else if (a == "--render") o.render_dir = next("a directory");
    else if (a == "--render-fps") o.render_fps = std::atof(next("frames per second"));
    else if (a == "--record") o.record = next("a file");
    else if (a == "--no-disturbances") o.disturbances = false;
    else if (a == "--quick") o.quick = true;
    else if (a == "--ground-truth") o.ground_truth = true;
    else if (a == "--check-estimate") o.check_estimate = true;
    else if (a == "--ground-prior") o.ground_prior = std::atof(next("metres"));
    else if (a == "--roll-gate") o.roll_gate = std::atof(next("rad/s"));
    else if (a == "--world-reference") o.world_reference = true;
    else if (a == "--drop-height") o.drop_height = std::atof(next("metres"));
    else if (a == "--walk") o.walk = true;
    else if (a == "--walk-speed") {
      o.walk = true;
      o.walk_speed = std::atof(next("m/s"));
    } else if (a == "--yaw-rate") o.yaw_rate = std::atof(next("rad/s"));
    else if (a == "--floor-friction") o.floor_friction = std::atof(next("mu"));
    else if (a == "--swing-gains") {
      const char* g = next("KP_LIN,KD_LIN,KP_ANG,KD_ANG");
      if (std::sscanf(g, "%lf,%lf,%lf,%lf", &o.swing_gains[0], &o.swing_gains[1], &o.swing_gains[2], &o.swing_gains[3]) != 4)
        return false;
    } else if (a == "--walk-height") o.walk_height_offset = std::atof(next("metres"));
    else if (a == "--contact-height") o.contact_height = std::atof(next("metres"));
    else if (a == "--lift-height") o.lift_height = std::atof(next("metres"));
    else if (a == "--compute-delay") o.compute_delay = std::atof(next("factor"));
    else if (a == "--hqp-active-set") o.hqp_active_set = true;
    else if (a == "--mpc-latency") o.mpc_latency = std::atoi(next("ticks"));
    else if (a == "--constant-height") o.constant_height = true;
    else if (a == "--swing-pd") {
      if (std::sscanf(next("KP,KD"), "%lf,%lf", &o.swing_pd[0], &o.swing_pd[1]) != 2) return false;
    }
    else if (a == "--walk-timing") {
      if (std::sscanf(next("PERIOD,STANCE"), "%lf,%lf", &o.walk_timing[0], &o.walk_timing[1]) != 2) return false;
    }
    else if (a == "--wrench-weight") o.wrench_weight = std::atof(next("weight"));
    else if (a == "--speed-tolerance") o.speed_tolerance = std::atof(next("fraction"));
    else if (a == "--run-velocity-integral") o.run_velocity_integral = std::atof(next("gain"));
    else if (a == "--run-wrench-weight") o.run_wrench_weight = std::atof(next("weight"));
    else if (a == "--loop-force-weight") o.loop_force_weight = std::atof(next("weight"));
    else if (a == "--body-gains") {
      const char* g = next("KP_LIN,KD_LIN,KP_ANG,KD_ANG");
      if (std::sscanf(g, "%lf,%lf,%lf,%lf", &o.body_gains[0], &o.body_gains[1], &o.body_gains[2], &o.body_gains[3]) != 4)
        return false;
    }
    else if (a == "-h" || a == "--help") {
      std::puts("biped_sim [--robot biped|humanoid] [--controller rd|fd|dmc] [--duration S] [--out DIR] [--no-disturbances] [--quick]\n"
                "          [--ground-truth] [--check-estimate] [--ground-prior SIGMA] [--roll-gate W] [--world-reference] [--record FILE]\n"
                "          [--walk] [--walk-speed V] [--yaw-rate W] [--lift-height H] [--walk-timing T,TST] [--walk-height DZ]\n"
                "          [--swing-gains KP_LIN,KD_LIN,KP_ANG,KD_ANG] [--wrench-weight W] [--run-wrench-weight W] [--run-velocity-integral K] [--loop-force-weight W]\n"
                "          [--speed-tolerance F]\n"
                "          [--contact-height H] [--compute-delay F] [--mpc-latency TICKS] [--constant-height] [--swing-pd KP,KD] [--hqp-active-set]\n"
                "          [--drop-height M] [--body-gains KP_LIN,KD_LIN,KP_ANG,KD_ANG] [--floor-friction MU]\n"
                "          [--render DIR] [--render-fps F]");
      std::exit(0);
    } else {
      std::fprintf(stderr, "unknown option %s (--help)\n", a.c_str());
      return false;
    }
  }
  return o.controller == "rd" || o.controller == "fd" || o.controller == "dmc";
}

/// eq. 18's PD gains from {kp_lin, kd_lin, kp_ang, kd_ang} (--body-gains, --swing-gains), the same
/// for the three controllers.
wbc::PdGains pdGains(const Scalar g[4]) {
  return {Vector3::Constant(g[2]), Vector3::Constant(g[3]), Vector3::Constant(g[0]), Vector3::Constant(g[1])};
}

template <class R>
int run(const Options& opt) {
  using D = typename R::Description;
  using Tree = typename D::Tree;
  using Loops = typename D::Loops;
  constexpr int NA = Tree::NV_ACTUATED, NQ = Tree::NQ, NV = Tree::NV;
  static_assert(NA <= kMaxAct);
  using Map = wbc::MechanismMap<Loops>;
  const Schedule sched = makeSchedule(opt);

  // --- Start-up (allocations allowed) -----------------------------------------------------------
  const Model<Tree> model = R::model();
  const LoopModel<Loops> loops = R::loops(model);
  const wbc::RobotParameters<D> params = R::parameters();
  static Data<Tree> data;
  static LoopData<Loops> ld;
  Vec<NQ> q0;
  if (!R::stance(model, loops, q0)) {
    std::fprintf(stderr, "%s: the start pose failed\n", R::name);
    return 2;
  }
  const Vec<NV> v0 = Vec<NV>::Zero();

  typename BackendOf<R>::type robot(R::mjcf);
  if (!robot.ok()) {
    std::fprintf(stderr, "%s\n", robot.error().c_str());
    return 2;
  }
  std::unique_ptr<sim::Renderer> renderer;  // --render
  sim::RenderSettings render_settings;
  render_settings.track_body = robot.mjBody(R::pelvis_body);
  long frames = 0;
  if (!opt.render_dir.empty()) {
    ::mkdir(opt.render_dir.c_str(), 0755);
    renderer = std::make_unique<sim::Renderer>(robot.mjModelPtr(), render_settings);
    if (!renderer->ok()) {
      std::fprintf(stderr, "--render: %s\n", renderer->error().c_str());
      return 2;
    }
  }
  // Floor / sole friction: the controllers' friction pyramids use μ = 0.6 (BipedGeometry::friction,
  // the MJCF's value). With the simulated μ equal to the controller's, forces on the pyramid's edge
  // make MuJoCo's soft contacts creep and the feet drift apart over the pushes; the simulated floor
  // gets a margin instead (as a real floor would need one): μ_sim = floor_friction.
  {
    mjModel* m = robot.mjModelPtr();
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_condim[g] >= 3) m->geom_friction[3 * g] = opt.floor_friction;
  }
  robot.resetTo(q0, v0);

  // State estimation (docs/estimation.md): simulated IMU and encoders with noise, bias and
  // quantisation; the Bloesch EKF fuses the IMU with the stance feet's kinematics through the
  // loops; contacts from the controller's normal forces. --ground-truth skips it.
  using Backend = typename BackendOf<R>::type;
  sim::SimSensorsT<Backend> sensors;
  sensors.reset(robot);
  estimation::EkfSettings es;
  es.acc_noise = sensors.options().acc.sigma * std::sqrt(robot.period());
  es.gyro_noise = sensors.options().gyro.sigma * std::sqrt(robot.period());
  es.ground_height_noise = opt.ground_prior;  // the floor is flat: stance soles at the start height (docs/estimation.md)
  static estimation::BloeschEkf<2> ekf(es);
  static estimation::FootKinematicsData<Loops> fkd;
  estimation::ContactDetector<2> contacts;
  contacts.reset(true);
  ekf.initialize(q0.template head<3>(), Quaternion(q0[6], q0[3], q0[4], q0[5]).normalized().toRotationMatrix());
  const Vec<NA> enc_sigma = Vec<NA>::Constant(sensors.options().encoderSigma());
  const std::array<int, 2> feet = {R::foot_body[0], R::foot_body[1]};
  const std::array<Vector3, 2> soles = {params.frame_placement[std::size_t(D::Contacts::frame[0])].p,
                                        params.frame_placement[std::size_t(D::Contacts::frame[1])].p};
  std::array<Vector3, 2> s_foot;
  std::array<Mat<3, NA>, 2> J_foot;
  hardware::StateUpdateOptions su_opt;
  su_opt.base_from_ground_truth = opt.ground_truth;
  long est_not_ok = 0;
  double est_v_err2 = 0, est_tilt_err2 = 0, est_z_err2 = 0;
  long est_n = 0;
  Vector3 est_drift = Vector3::Zero();  // last (estimate - truth) of x, y and yaw
  // --out: the estimate beside the truth per tick, in the columns of test_estimation_mujoco's CSV
  // (scripts/plot_estimation.py plots either).
  std::vector<std::array<float, 15>> est_log;
  estimation::SoleRotationGate<2> roll_gate;  // --roll-gate: a turning stance sole is not a fixed point
  roll_gate.max_rate = opt.roll_gate;

  auto ctrl = sim::makeController<R>(opt.controller.c_str(), model, loops, params);
  if (ctrl && opt.hqp_active_set) ctrl->setHqpHotStart(false);
  if (!ctrl) {
    std::fprintf(stderr, "controller %s for %s not compiled in\n", opt.controller.c_str(), R::name);
    return 2;
  }
  ctrl->setBodyGains(pdGains(opt.body_gains));
  const wbc::PdGains swing_gains = pdGains(opt.swing_gains);
  ctrl->setSwingGains(swing_gains);
  ctrl->setLevel2Weights(opt.wrench_weight, opt.loop_force_weight);
  // The contact-wrench weight of each tick: in a gait with flight phases --run-wrench-weight (0.2;
  // docs/locomotion.md, "The run's speed": at the task's 1e-2 the swing task took the running
  // stance's propulsion, the WBC's net forward force over a stance ~0 where the MPC planned
  // +140-230 N, and the run reached 1.3 of 1.6 m/s), else --wrench-weight or the task's default.
  const Scalar base_wrench_weight =
      opt.wrench_weight >= 0 ? opt.wrench_weight : wbc::ContactWrenchTracking{}.weight;
  Scalar wrench_weight = base_wrench_weight;

  // Locomotion (--walk): the planner (gait schedule, footholds, centroidal MPC at 100 Hz, swing
  // trajectories) gives each tick's contact mode, body and swing-foot references and the contact
  // wrenches f^mpc; its single rigid body, nominal footholds, sole size and CoM height come from
  // the model at the start pose.
  static locomotion::LocomotionPlanner<10> planner;
  // --mpc-latency: the MPC "thread" (emulated deterministically: solved when the planner posts the
  // problem, handed back --mpc-latency ticks after the measurement it was built from)
  static locomotion::CentroidalMpc<10> mpc_worker;
  static locomotion::MpcInput<10> mpc_request;
  static locomotion::MpcTrajectory<10> mpc_solution;
  long mpc_stamp = 0, mpc_due = -1, planner_ticks = 0;
  std::vector<double> planner_us;
  locomotion::LocomotionMeasurement lm;
  locomotion::LocomotionCommand lcmd;
  locomotion::PlannerReferences lrefs;
  const std::vector<WalkSegment> segments = walkSegments(opt);
  std::vector<double> mpc_us;
  std::array<long, 4> phase_ticks{};
  std::vector<Scalar> seg_speed_sum(segments.size(), 0.0);
  std::vector<long> seg_speed_n(segments.size(), 0);
  Scalar max_foot_err = 0;
  double swing_res2 = 0, swing_des2 = 0;  // sums over the swing feet of the computed ticks
  long swing_n = 0;
  long mpc_not_ok = 0;
  if (opt.walk) {
    planner.mpc.model = locomotion::srbModelFromTree(model, data, q0, 0);  // data: kinematics of q0
    locomotion::measureLocomotion<D>(data, params, v0, lm);
    const Scalar ground = 0.5 * (lm.sole[0].z() + lm.sole[1].z());
    const Vector3 c0 = lm.p + lm.R * planner.mpc.model.com_in_body;
    const Matrix3 Ryaw = rotZ(yawOf(lm.R));
    for (int sd = 0; sd < 2; ++sd)
      planner.footstep.nominal_offset[sd] = Vector3(0, (Ryaw.transpose() * (lm.sole[sd] - c0)).y(), 0);
    planner.footstep.ground_height = ground;
    Scalar half_l = 0, half_w = 0;
    for (int i = 0; i < D::Contacts::nvert[0]; ++i) {
      half_l = std::max(half_l, std::abs(params.vertices[0][std::size_t(i)].x()));
      half_w = std::max(half_w, std::abs(params.vertices[0][std::size_t(i)].y()));
    }
    planner.mpc.settings.half_length = half_l;
    planner.mpc.settings.half_width = half_w;
    planner.mpc.settings.friction = params.friction[0];
    lcmd.height = c0.z() - ground + opt.walk_height_offset;
    planner.swing_settings.lift_height = opt.lift_height;
    planner.settings.flight_height_reference = !opt.constant_height;
    planner.settings.velocity_integral_gain[std::size_t(locomotion::GaitType::Run)] = opt.run_velocity_integral;
    if (opt.walk_timing[0] > 0) planner.schedule.settings.walk = {opt.walk_timing[0], opt.walk_timing[1]};
    if (opt.mpc_latency > 0) {
      planner.settings.external_mpc = true;
      mpc_worker.model = planner.mpc.model;
      mpc_worker.settings = planner.mpc.settings;
      planner_us.reserve(std::size_t(sched.end / robot.period()) + 16);
    }
    planner.reset(lm);
    mpc_us.reserve(std::size_t(sched.end / (planner.settings.mpc_every * robot.period())) * 2 + 16);
    std::printf("locomotion: SRB mass %.1f kg, CoM height %.3f m, feet at y = %+.3f / %+.3f m, sole %.3f x %.3f m\n",
                planner.mpc.model.mass, lcmd.height, planner.footstep.nominal_offset[0].y(),
                planner.footstep.nominal_offset[1].y(), 2 * half_l, 2 * half_w);
  }

  hardware::SafetySupervisor<NA> safety(hardware::safetyConfig(model, 2.0));
  const Vec<NA> effort = robot.effortLimits();

  // Low-level command gains (the drives, every 0.5 ms substep): the WBC torque is feed-forward;
  // q_des / v_des are the WBC's motion predicted one tick ahead (q + v dt + ½ v̇* dt², v + v̇* dt),
  // so the PD only resists deviations from the commanded motion within a tick. Small gains: the
  // WBC stays in charge.
  Vec<NA> kp, kd;
  sim::driveGains<Tree>(kp, kd);
  static Data<Tree> spik_data;  // --swing-pd
  static LoopData<Loops> spik_ld;
  bool spik_started[2] = {false, false};
  Vec<NA> spik_prev[2] = {Vec<NA>::Zero(), Vec<NA>::Zero()};
  // Table IV's ankle rows: each ankle-pitch joint (the serial joint above the foot) against its
  // reference for the next tick: SPIK's joint target on a swing leg under --swing-pd (its rate by
  // differencing), else the WBC's own predicted motion q + v dt + ½ v̇* dt², v + v̇* dt.
  static constexpr int ankle_pitch_body[2] = {Tree::parents[std::size_t(R::foot_body[0])],
                                              Tree::parents[std::size_t(R::foot_body[1])]};
  Scalar ankle_ref[2][2] = {{0, 0}, {0, 0}}, ankle_spik_prev[2] = {0, 0};

  // References: the pelvis at the start pose, upright; feet where they start; half the weight per foot.
  // The pelvis pose is held in the support frame of the two soles (wbc/support_frame.hpp): it
  // follows the feet when they creep and the estimated base position when it drifts, so the legs
  // never lean against the floor to reach a point fixed in the world (--world-reference does that).
  wbc::References<D> ref = wbc::holdReferences<D>(model, data, params, q0);  // mode 0: all contacts closed
  ref.frame[R::pelvis_frame].R = Matrix3::Identity();
  const Vector3 p0 = q0.template head<3>();
  wbc::StanceAnchor<D> anchor;
  const auto both_feet = D::Modes::template At<0>::active;
  if (!anchor.capture(data, params, both_feet, SE3(Matrix3::Identity(), p0))) {  // data: kinematics of q0
    std::fprintf(stderr, "%s: no support frame at the start pose\n", R::name);
    return 2;
  }

  const long n_ticks = long(std::lround(sched.end / robot.period()));
  if (!opt.out_dir.empty() && !opt.ground_truth) est_log.reserve(std::size_t(n_ticks));
  examples::StateRecorder<D> recorder;  // --record: every tick's (q, v, references), for bench_rd_vs_fd --replay
  if (!opt.record.empty() && !recorder.open(opt.record, R::name)) {
    std::fprintf(stderr, "cannot write %s\n", opt.record.c_str());
    return 2;
  }
  std::vector<LogRow> log;
  log.reserve(std::size_t(n_ticks) + 1);
  std::vector<double> tick_us;
  tick_us.reserve(std::size_t(n_ticks) + 1);
  std::vector<EventResult> events;
  events.reserve(sched.events.size());
  std::vector<long> event_tick;
  for (const Event& e : sched.events) event_tick.push_back(long(std::lround(e.t / robot.period())));

  Vec<NQ> q = q0;
  Vec<NV> v = v0;
  wbc::WbcOutput<D> out;
  hardware::JointCommandT<NA> cmd, pending;
  double max_delay_us = 0, sum_delay_us = 0;
  Scalar pending_at = -1, busy_until = -1;  // --compute-delay: when the pending command takes effect, the controller is free
  long skipped_ticks = 0;
  std::size_t next_event = 0;
  long negative_lambda_ticks = 0;
  Scalar min_lambda = 0;
  long qp_failures = 0, fallback_ticks = 0, state_failures = 0, wbc_limit_ticks = 0, drive_sat_ticks = 0;
  int consecutive_failures = 0;
  Scalar max_pitch = 0, max_roll = 0, max_vx = 0, max_tau_ratio = 0, max_track_y = 0, max_track_z = 0;
  bool fell = false;
  Scalar t_fall = -1, t_safe = -1;
  const Scalar dt = robot.period();

  std::printf("biped_sim: %s, controller %s, %.1f s, %zu disturbances, drop height %.2f m\n", R::name, ctrl->name(), sched.end,
              sched.events.size(), opt.drop_height);

  // position of each loop-driven serial joint in the serial model's actuated order (DMC's tau_serial)
  using STree = wbc::SerialTree_t<Loops>;
  std::array<int, std::size_t(Map::NS)> serial_driven_pos{};
  for (int k = 0; k < Map::NS; ++k) {
    const int kv = Map::serial_v[std::size_t(k)], b = Tree::bodyOfV(kv);
    const int sb = wbc::SerialTree<Loops>::full_to_serial[std::size_t(b)];
    const int ks = STree::idx_v[std::size_t(sb)] + kv - Tree::idx_v[std::size_t(b)];
    for (int i = 0; i < STree::NV_ACTUATED; ++i)
      if (STree::actuated_v[std::size_t(i)] == ks) serial_driven_pos[std::size_t(k)] = i;
  }

  // --- The control loop -------------------------------------------------------------------------
  for (long k = 0; k < n_ticks; ++k) {
    const Scalar t = k * dt;
    const hardware::RobotReadingT<NA> truth = robot.read();
    const hardware::RobotReadingT<NA> r = opt.ground_truth ? truth : sensors.read(robot);
    safety.onReading(r);
    if (!safety.engaged()) {
      const auto su = hardware::updateState<Loops>(model, data, loops, ld, r, q, v, su_opt);
      if (!opt.ground_truth && su.ok()) {
        bool ok = ekf.predict(r.imu, dt) == estimation::EstimatorStatus::Ok;
        ok = ok && estimation::footKinematics(model, data, loops, ld, q, feet, soles, fkd, s_foot, J_foot) ==
                       estimation::EstimatorStatus::Ok;
        const auto& c = contacts.update({out.wrench[0][5], out.wrench[1][5]});  // last tick's normal forces
        // A stance sole that turns (slaps flat at an impact, rolls onto an edge) is out of the update
        // while it turns faster than --roll-gate (estimation::SoleRotationGate: world orientation
        // from the estimate and the leg kinematics, over 10 ticks), and re-anchored after.
        std::array<bool, 2> still{true, true};
        if (ok && opt.roll_gate > 0) {
          std::array<Matrix3, 2> Rwf;
          for (std::size_t i = 0; i < 2; ++i)
            Rwf[i] = ekf.rotation() * data.oMi[0].R.transpose() * data.oMi[std::size_t(feet[i])].R;
          still = roll_gate.update(Rwf, dt);
        }
        for (int i = 0; ok && i < 2; ++i)
          ekf.update(i, c[std::size_t(i)] && still[std::size_t(i)], s_foot[std::size_t(i)], J_foot[std::size_t(i)], enc_sigma);
        if (!ok) ++est_not_ok;
        ekf.writeBase(q, v);
        const Matrix3 Rt = Quaternion(truth.base_pose[6], truth.base_pose[3], truth.base_pose[4], truth.base_pose[5]).toRotationMatrix();
        const Vector3 vt = Rt * truth.base_twist.template tail<3>();  // true base velocity, world
        est_v_err2 += (ekf.velocity() - vt).squaredNorm();
        const Vector3 zt = Rt.col(2), ze = ekf.rotation().col(2);
        est_tilt_err2 += std::pow(std::atan2(zt.cross(ze).norm(), zt.dot(ze)), 2);
        est_z_err2 += std::pow(ekf.position().z() - truth.base_pose[2], 2);
        const Matrix3 Re = ekf.rotation();
        est_drift << ekf.position().x() - truth.base_pose[0], ekf.position().y() - truth.base_pose[1],
            std::remainder(std::atan2(Re(1, 0), Re(0, 0)) - std::atan2(Rt(1, 0), Rt(0, 0)), 2 * kPi);
        ++est_n;
        if (!opt.out_dir.empty()) {
          const Vector3& ve = ekf.velocity();
          auto rollPitch = [](const Matrix3& Rm) {
            return Vec<2>(std::atan2(Rm(2, 1), Rm(2, 2)), std::asin(std::clamp(-Rm(2, 0), Scalar(-1), Scalar(1))));
          };
          const Vec<2> rpt = rollPitch(Rt), rpe = rollPitch(Re);
          est_log.push_back({float(t + dt), float(vt.x()), float(vt.y()), float(vt.z()), float(ve.x()), float(ve.y()),
                             float(ve.z()), float(rpt.x()), float(rpt.y()), float(rpe.x()), float(rpe.y()),
                             float(truth.base_pose[2]), float(ekf.position().z()), float(est_drift.head<2>().norm()),
                             float(est_drift.z())});
        }
      }
      if (!su.ok()) {
        ++state_failures;
        if (su.status == hardware::StateUpdateStatus::PositionSolverFailed ||
            su.status == hardware::StateUpdateStatus::InvalidReading)
          safety.engage(hardware::SafeModeReason::StateUpdate);
      }
    }

    // References (eq. 18 is applied by the controller: a* = a_ref + Kd (v_ref − v) + Kp (p_ref − p)).
    Scalar y, dy, ddy, z, dz, ddz;
    fadedSine(t, sched.sway_begin, sched.sway_end, sched.amplitude, sched.frequency, y, dy, ddy);
    fadedSine(t, sched.squat_begin, sched.squat_end, sched.amplitude, sched.frequency, z, dz, ddz);
    auto& body_ref = ref.frame[R::pelvis_frame];
    bool anchored = false;
    std::size_t seg = 0;
    if (opt.walk) {
      while (seg + 1 < segments.size() && t >= segments[seg].t_end) ++seg;
      lcmd.velocity = Vector3(segments[seg].speed, 0, 0);
      lcmd.yaw_rate = segments[seg].yaw_rate;
      forwardKinematics(model, data, q);
      locomotion::measureLocomotion<D>(data, params, v, lm);
      // touchdown check (gait.hpp), --contact-height H: a sole within H of the ground counts as in
      // contact (a kinematic contact estimate from the controller's state); default off
      for (int sd = 0; sd < 2; ++sd) lm.contact[sd] = lm.sole[sd].z() - planner.footstep.ground_height < opt.contact_height;
      lm.contact_valid = opt.contact_height > 0;
      if (mpc_due >= 0 && planner_ticks >= mpc_due) {  // the MPC "thread" hands its solution back
        planner.publishMpcSolution(mpc_solution, mpc_stamp);
        mpc_due = -1;
      }
      const auto c0 = std::chrono::steady_clock::now();
      const locomotion::PlannerStatus ps = planner.update(dt, lcmd, lm, lrefs);
      const auto c1 = std::chrono::steady_clock::now();
      ++planner_ticks;
      if (ps.solved_this_tick) {
        mpc_us.push_back(std::chrono::duration<double, std::micro>(c1 - c0).count());
        if (ps.mpc != locomotion::MpcStatus::Optimal) ++mpc_not_ok;
      }
      if (opt.mpc_latency > 0) {
        planner_us.push_back(std::chrono::duration<double, std::micro>(c1 - c0).count());
        if (mpc_due < 0 && planner.takeMpcRequest(mpc_request, mpc_stamp)) {  // the thread is free: solve
          const auto s0 = std::chrono::steady_clock::now();
          if (mpc_worker.solve(mpc_request) != locomotion::MpcStatus::Optimal) ++mpc_not_ok;
          mpc_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - s0).count());
          mpc_solution = mpc_worker.trajectory();
          mpc_due = mpc_stamp + opt.mpc_latency;
        }
      }
      locomotion::writeReferences<D>(lrefs, R::pelvis_frame, ref);
      const Scalar w = planner.schedule.timing().flight() > 0 && opt.run_wrench_weight >= 0 ? opt.run_wrench_weight
                                                                                           : base_wrench_weight;
      if (w != wrench_weight) {
        wrench_weight = w;
        ctrl->setLevel2Weights(w, -1);
      }
      ++phase_ticks[std::size_t(ref.mode)];
      for (int sd = 0; sd < 2; ++sd)  // swing tracking on the controller's state (last tick's motion)
        if (!wbc::inContact(lrefs.phase, sd)) max_foot_err = std::max(max_foot_err, (lrefs.foot[sd].p - lm.sole[sd]).norm());
    } else if (!opt.world_reference) {
      forwardKinematics(model, data, q);
      anchored = anchor.apply(data, params, body_ref);
    }
    if (!opt.walk) {
      if (!anchored) {
        body_ref.R = Matrix3::Identity();
        body_ref.p = p0;
      }
      body_ref.p += Vector3(0, y, z);
      body_ref.twist << 0, 0, 0, 0, dy, dz;
      body_ref.accel << 0, 0, 0, 0, ddy, ddz;
    }

    float us = 0;
    const bool busy = opt.compute_delay > 0 && t + 1e-12 < busy_until;
    if (busy) ++skipped_ticks;
    const bool computed = !safety.engaged() && !busy;
    if (computed) {
      recorder.write(q, v, ref, wrench_weight);
      const auto c0 = std::chrono::steady_clock::now();
      const wbc::WbcStatus st = ctrl->tick(q, v, ref, out);
      const auto c1 = std::chrono::steady_clock::now();
      us = float(std::chrono::duration<double, std::micro>(c1 - c0).count());
      tick_us.push_back(us);
      if (st != wbc::WbcStatus::Ok) {
        ++qp_failures;
        if (++consecutive_failures > 200) safety.engage(hardware::SafeModeReason::Controller);
      } else {
        consecutive_failures = 0;
      }
      if (out.fallback) ++fallback_ticks;
      if (opt.walk && !out.fallback && lrefs.phase != wbc::ContactPhase::DS) {
        // Swing task residual: the swing sole's acceleration J v̇ + J̇ v of the solution against the
        // task's desired acceleration a* (eq. 18's PD law with the swing gains), linear part.
        computeJointJacobians(model, data, q);
        computeBiasAccelerations(model, data, q, v);
        for (int sd = 0; sd < 2; ++sd) {
          if (wbc::inContact(lrefs.phase, sd)) continue;
          const int f = D::Contacts::frame[std::size_t(sd)], b = D::Frames::body[std::size_t(f)];
          const SE3& Xf = params.frame_placement[std::size_t(f)];
          Mat<6, NV> Jf;
          getFrameJacobian(model, data, b, Xf, ReferenceFrame::LocalWorldAligned, Jf);
          const Motion a_qp = Jf * out.vdot + frameBiasAcceleration(model, data, b, Xf, ReferenceFrame::LocalWorldAligned);
          const Motion tw = Jf * v;
          const Motion a_des = wbc::pdAcceleration(wbc::framePlacement(data, params, f), tw, ref.frame[std::size_t(f)], swing_gains);
          swing_res2 += (a_qp.tail<3>() - a_des.tail<3>()).squaredNorm();
          swing_des2 += a_des.tail<3>().squaredNorm();
          ++swing_n;
        }
      }
      if (ctrl->minContactCoefficient() < -1e-6) ++negative_lambda_ticks;
      min_lambda = std::min(min_lambda, ctrl->minContactCoefficient());
      if (out.limit_exceeded) ++wbc_limit_ticks;
      for (int i = 0; i < NA; ++i) {
        const int iv = Tree::actuated_v[std::size_t(i)];
        const Scalar qa = r.q_act[i], va = r.v_act[i], a = out.fallback ? 0 : out.vdot[iv];
        cmd.tau_ff[i] = out.tau[i];
        cmd.q_des[i] = qa + va * dt + 0.5 * a * dt * dt;
        cmd.v_des[i] = va + a * dt;
        cmd.kp[i] = kp[i];
        cmd.kd[i] = kd[i];
      }
      for (int sd = 0; sd < 2; ++sd) {
        const int iq = Tree::idx_q[std::size_t(ankle_pitch_body[sd])], iv = Tree::idx_v[std::size_t(ankle_pitch_body[sd])];
        const Scalar a = out.fallback ? 0 : out.vdot[iv];
        ankle_ref[sd][0] = q[iq] + v[iv] * dt + 0.5 * a * dt * dt;
        ankle_ref[sd][1] = v[iv] + a * dt;
      }
      // --swing-pd KP,KD (Fig. 5's SPIK): the swing leg's drives track joint references of the swing
      // trajectory: leg IK of the sole reference (Gauss-Newton on the leg's serial DoFs), then the
      // loops' inverse solver (eq. 8) for the motors; v_des by differencing the targets.
      if (opt.walk && opt.swing_pd[0] > 0 && !out.fallback) {
        for (int sd = 0; sd < 2; ++sd) {
          if (wbc::inContact(lrefs.phase, sd)) {
            spik_started[sd] = false;
            continue;
          }
          const int f = D::Contacts::frame[std::size_t(sd)];
          Vec<NQ> qi;
          const bool ok = sd == 0 ? locomotion::swingLegReferences<Loops, R::foot_body[0]>(
                                        model, spik_data, loops, spik_ld, q, params.frame_placement[std::size_t(f)],
                                        ref.frame[std::size_t(f)], qi).ok
                                  : locomotion::swingLegReferences<Loops, R::foot_body[1]>(
                                        model, spik_data, loops, spik_ld, q, params.frame_placement[std::size_t(f)],
                                        ref.frame[std::size_t(f)], qi).ok;
          if (!ok) continue;
          {
            const Scalar qa = qi[Tree::idx_q[std::size_t(ankle_pitch_body[sd])]];
            ankle_ref[sd][0] = qa;
            if (spik_started[sd]) ankle_ref[sd][1] = (qa - ankle_spik_prev[sd]) / dt;
            ankle_spik_prev[sd] = qa;
          }
          static constexpr int leg_root[2] = {Tree::bodyOfV(locomotion::legDofs<Tree, R::foot_body[0]>()[0]),
                                              Tree::bodyOfV(locomotion::legDofs<Tree, R::foot_body[1]>()[0])};
          for (int i = 0; i < NA; ++i) {
            const int iv = Tree::actuated_v[std::size_t(i)], bi = Tree::bodyOfV(iv);
            if (!Tree::supports(leg_root[sd], bi)) continue;  // not this leg
            const Scalar qt = qi[Tree::idx_q[std::size_t(bi)]];
            const Scalar vt = spik_started[sd] ? (qt - spik_prev[sd][i]) / dt : r.v_act[i];
            spik_prev[sd][i] = qt;
            const bool motor = Tree::mechanisms[std::size_t(bi)] == Mechanism::Parallel;
            cmd.q_des[i] = qt;
            cmd.v_des[i] = vt;
            cmd.kp[i] = motor ? opt.swing_pd[0] / 3 : opt.swing_pd[0];
            cmd.kd[i] = motor ? opt.swing_pd[1] / 3 : opt.swing_pd[1];
          }
          spik_started[sd] = true;
        }
      }
    }
    if (safety.engaged() && t_safe < 0) t_safe = t;
    // Compute delay (--compute-delay F): a tick's command reaches the drives F × (its controller
    // time) after its reading, at the first substep after that; the previous command drives until
    // then. A tick still computing at the next period's reading makes the loop skip that period's
    // controller tick (the tick after it reads the newest state), as a loop on a slower computer.
    // Tick times are capped at 2 ms before scaling (host preemptions are not compute time).
    const hardware::JointCommandT<NA> filtered = safety.filter(cmd);
    const bool delayed = opt.compute_delay > 0 && !safety.engaged();
    auto deliverDue = [&](Scalar now) {  // the pending command reaches the drives once due
      if (pending_at >= 0 && now + 1e-12 >= pending_at) {
        robot.write(pending);
        pending_at = -1;
      }
    };
    if (delayed) deliverDue(t);  // due at this period's start: before this tick's command replaces it
    if (delayed && computed) {
      const Scalar d = opt.compute_delay * std::min(Scalar(us), Scalar(2000)) * 1e-6;
      pending = filtered;
      pending_at = busy_until = t + d;
      max_delay_us = std::max(max_delay_us, d * 1e6);
      sum_delay_us += d * 1e6;
    }
    if (!delayed) robot.write(filtered);

    if (next_event < sched.events.size() && k == event_tick[next_event]) {
      const Event& e = sched.events[next_event];
      const Vector3* pt = e.at_com ? nullptr : &e.point;
      robot.applyImpulse(R::pelvis_body, e.impulse, 0.01, pt);
      EventResult er;
      er.ev = e;
      const Matrix3 Rb = Quaternion(truth.base_pose[6], truth.base_pose[3], truth.base_pose[4], truth.base_pose[5]).toRotationMatrix();
      er.pitch0 = std::asin(std::clamp(-Rb(2, 0), Scalar(-1), Scalar(1)));
      events.push_back(er);
      ++next_event;
    }
    if (delayed) {
      const Scalar h = dt / robot.substeps();
      for (int j = 0; j < robot.substeps(); ++j) {
        deliverDue(t + j * h);
        robot.substep();
      }
      robot.refreshReading();
    } else {
      robot.step();
    }

    if (renderer && (k + 1) * dt >= frames / opt.render_fps - 1e-9) {
      char name[32];
      std::snprintf(name, sizeof(name), "/frame_%05ld.ppm", frames);
      if (!renderer->writeFrame(robot.mjDataPtr(), opt.render_dir + name)) {
        std::fprintf(stderr, "--render: %s\n", renderer->error().c_str());
        return 2;
      }
      ++frames;
    }
    // Log the state after the step (true state: ground truth of the backend).
    const hardware::RobotReadingT<NA>& s = robot.read();
    const Matrix3 Rs = Quaternion(s.base_pose[6], s.base_pose[3], s.base_pose[4], s.base_pose[5]).toRotationMatrix();
    const Vector3 vel = Rs * s.base_twist.template tail<3>();
    const Scalar pitch = std::asin(std::clamp(-Rs(2, 0), Scalar(-1), Scalar(1)));
    const Scalar roll = std::atan2(Rs(2, 1), Rs(2, 2)), yaw = std::atan2(Rs(1, 0), Rs(0, 0));
    LogRow row{};
    row.t = float(t + dt);
    for (int i = 0; i < 3; ++i) {
      row.p[i] = float(s.base_pose[i]);
      row.p_ref[i] = float(ref.frame[R::pelvis_frame].p[i]);
      row.vel[i] = float(vel[i]);
    }
    row.roll = float(roll);
    row.pitch = float(pitch);
    row.yaw = float(yaw);
    const auto& applied = robot.lastTorque();
    bool sat = false;
    for (int i = 0; i < NA; ++i) {
      row.tau_wbc[i] = float(out.tau_unclamped[i]);
      row.tau_applied[i] = float(applied[i]);
      sat = sat || std::abs(applied[i]) >= effort[i] - 1e-9;
      max_tau_ratio = std::max(max_tau_ratio, std::abs(out.tau_unclamped[i]) / effort[i]);
    }
    if (sat) ++drive_sat_ticks;
    for (int k = 0; k < Map::NS; ++k) row.tau_serial[k] = float(out.tau_serial[serial_driven_pos[std::size_t(k)]]);
    row.tick_us = us;
    row.min_lambda_c = float(ctrl->minContactCoefficient());
    row.vmax_act = float(s.v_act.cwiseAbs().maxCoeff());
    for (int sd = 0; sd < 2; ++sd)
      for (int i = 0; i < 3; ++i) {
        row.force[sd][i] = float(out.wrench[sd][3 + i]);
        row.force_ref[sd][i] = float(ref.wrench[std::size_t(sd)][3 + i]);
      }
    if (!opt.out_dir.empty()) {  // a CSV column only: not computed for runs without logs
      jacobianCenterOfMass(model, data, q);
      const Vector3 vc = data.Jcom * v;
      for (int i = 0; i < 3; ++i) row.com_vel[i] = float(vc[i]);
    }
    for (int sd = 0; sd < 2; ++sd)
      for (int i = 0; i < 3; ++i)
        row.foot[sd][i] = float(robot.mjDataPtr()->xpos[3 * robot.mjBody(R::foot_body[sd]) + i]);
    row.status = int(out.status);
    row.qp_status = int(out.qp_status);
    row.fallback = out.fallback ? 1 : 0;
    row.motor_limit_exceeded = out.limit_exceeded ? 1 : 0;
    row.qp_iterations = out.qp_iterations;
    row.safe_mode = safety.engaged() ? 1 : 0;
    row.event = next_event > 0 && k == event_tick[next_event - 1] ? int(next_event) : 0;
    row.mode = ref.mode;
    row.v_cmd = opt.walk ? float(planner.filteredVelocity().x()) : 0.0f;
    {
      Vec<NQ> qt;
      Vec<NV> vt;
      robot.trueState(qt, vt);
      for (int sd = 0; sd < 2; ++sd) {
        row.ankle[sd][0] = float(qt[Tree::idx_q[std::size_t(ankle_pitch_body[sd])]]);
        row.ankle[sd][1] = float(vt[Tree::idx_v[std::size_t(ankle_pitch_body[sd])]]);
        row.ankle[sd][2] = float(ankle_ref[sd][0]);
        row.ankle[sd][3] = float(ankle_ref[sd][1]);
      }
    }
    for (int sd = 0; sd < 2; ++sd)
      for (int i = 0; i < 3; ++i) {
        row.sole[sd][i] = float(lm.sole[sd][i]);
        row.sole_ref[sd][i] = float(ref.frame[std::size_t(D::Contacts::frame[std::size_t(sd)])].p[i]);
      }
    if (opt.walk) {
      // mean forward speed (along the heading) over the second half of each command segment
      const Scalar t0 = seg == 0 ? 0 : segments[seg - 1].t_end;
      if (t >= 0.5 * (t0 + segments[seg].t_end)) {
        seg_speed_sum[seg] += vel.x() * std::cos(yaw) + vel.y() * std::sin(yaw);
        ++seg_speed_n[seg];
      }
    }
    log.push_back(row);

    max_pitch = std::max(max_pitch, std::abs(pitch));
    max_roll = std::max(max_roll, std::abs(roll));
    max_vx = std::max(max_vx, vel.x());
    if (next_event == 0) {  // tracking error before the disturbances
      max_track_y = std::max(max_track_y, std::abs(s.base_pose[1] - ref.frame[R::pelvis_frame].p.y()));
      max_track_z = std::max(max_track_z, std::abs(s.base_pose[2] - ref.frame[R::pelvis_frame].p.z()));
    }
    if (!events.empty()) {
      EventResult& er = events.back();
      er.max_pitch_dev = std::max(er.max_pitch_dev, std::abs(pitch - er.pitch0));
      er.max_vx = std::max(er.max_vx, vel.x());
      er.max_vy = std::max(er.max_vy, std::abs(vel.y()));
      er.max_tick_us = std::max(er.max_tick_us, Scalar(us));
    }
    // Fallen: the pelvis tilted by more than 0.6 rad or dropped by more than 0.25 m.
    if (std::acos(std::clamp(Rs(2, 2), Scalar(-1), Scalar(1))) > 0.6 || s.base_pose[2] < p0.z() - 0.25) {
      fell = true;
      t_fall = t + dt;
      if (!events.empty()) events.back().fell = true;
      break;
    }
  }

  if (!opt.record.empty()) {
    if (!recorder.close()) std::fprintf(stderr, "writing %s failed\n", opt.record.c_str());
    else std::printf("recorded %ld ticks in %s\n", recorder.count(), opt.record.c_str());
  }

  // --- Summary ----------------------------------------------------------------------------------
  constexpr Scalar deg = 180 / kPi;
  const double med = percentile(tick_us, 0.5), p99 = percentile(tick_us, 0.99),
               mx = percentile(tick_us, 1.0);
  std::printf("\n== summary: %s %s ==\n", R::name, ctrl->name());
  if (fell) std::printf("result                 FELL at t = %.3f s\n", t_fall);
  else std::printf("result                 stayed up (%.1f s simulated)\n", sched.end);
  std::printf("max |pitch|            %.2f deg   max |roll| %.2f deg\n", max_pitch * deg, max_roll * deg);
  std::printf("max forward speed      %.3f m/s\n", max_vx);
  std::printf("tracking (sway/squat)  max |y - y_ref| %.1f mm, max |z - z_ref| %.1f mm\n", 1e3 * max_track_y,
              1e3 * max_track_z);
  std::printf("motor torque limits    %ld ticks with a controller torque beyond a motor limit (max |tau|/limit "
              "%.2f), %ld ticks with a saturated drive\n",
              wbc_limit_ticks, max_tau_ratio, drive_sat_ticks);
  std::printf("controller failures    %ld ticks not Ok (%ld on fallback torques), %ld state-update failures, "
              "safe mode %s\n",
              qp_failures, fallback_ticks, state_failures, safety.engaged() ? to_string(safety.reason()) : "never");
  std::printf("pyramid coefficients   %ld ticks with a negative λ_c on an Optimal solution (min %.3g N; known HQP "
              "warm-start issue)\n",
              negative_lambda_ticks, min_lambda);
  if (safety.engaged())
    std::printf("safe mode              engaged at t = %.3f s (reading check: %s, joint %d)\n", t_safe,
                hardware::to_string(safety.lastReadingFault().status), safety.lastReadingFault().joint);
  if (opt.ground_truth) std::printf("state                  ground truth of the simulator (--ground-truth)\n");
  else std::printf("state estimate         Bloesch EKF on simulated IMU + encoders: base velocity RMSE %.4f m/s, tilt "
                   "RMSE %.3f deg, height RMSE %.1f mm, %ld ticks with an estimator failure; at the end x-y drift "
                   "%.1f mm, yaw drift %.2f deg\n",
                   est_n ? std::sqrt(est_v_err2 / double(est_n)) : 0.0, est_n ? std::sqrt(est_tilt_err2 / double(est_n)) * 180 / kPi : 0.0,
                   est_n ? 1e3 * std::sqrt(est_z_err2 / double(est_n)) : 0.0, est_not_ok,
                   1e3 * est_drift.head<2>().norm(), est_drift.z() * 180 / kPi);
  std::printf("controller tick        median %.0f us, p99 %.0f us, max %.0f us over %zu ticks "
              "(wall clock, std::chrono::steady_clock, shared machine)\n",
              med, p99, mx, tick_us.size());
  if (opt.compute_delay > 0)
    std::printf("compute delay          %.1f x the tick time: mean %.0f us, max %.0f us; %ld periods skipped (controller busy)\n",
                opt.compute_delay, tick_us.empty() ? 0.0 : sum_delay_us / double(tick_us.size()), max_delay_us,
                skipped_ticks);
  if (opt.walk) {
    std::printf("locomotion             ticks DS %ld, LS %ld, RS %ld, NS %ld; max swing-foot error %.1f mm\n", phase_ticks[0],
                phase_ticks[1], phase_ticks[2], phase_ticks[3], 1e3 * max_foot_err);
    std::printf("swing task             RMS |p̈_solution - p̈*| %.2f m/s², RMS |p̈*| %.2f m/s² (linear, over the swing ticks)\n",
                std::sqrt(swing_res2 / double(std::max<long>(1, swing_n))),
                std::sqrt(swing_des2 / double(std::max<long>(1, swing_n))));
    if (opt.mpc_latency > 0)
      std::printf("MPC (N = 10, 100 Hz)   off the control tick, used %d ticks after its measurement: %zu solves, %ld not "
                  "optimal, solve median %.0f us, max %.0f us; planner tick median %.0f us, max %.0f us\n",
                  opt.mpc_latency, mpc_us.size(), mpc_not_ok, percentile(mpc_us, 0.5),
                  percentile(mpc_us, 1.0), percentile(planner_us, 0.5), percentile(planner_us, 1.0));
    else
      std::printf("MPC (N = 10, 100 Hz)   %zu solves, %ld not optimal; planner tick with a solve: median %.0f us, max %.0f us\n",
                  mpc_us.size(), mpc_not_ok, percentile(mpc_us, 0.5), percentile(mpc_us, 1.0));
    for (std::size_t i = 0; i < segments.size(); ++i)
      std::printf("segment %zu  %5.1f-%5.1f s  command %.2f m/s  mean forward speed (2nd half) %.3f m/s\n", i,
                  i == 0 ? 0.0 : segments[i - 1].t_end, segments[i].t_end, segments[i].speed,
                  seg_speed_n[i] ? seg_speed_sum[i] / Scalar(seg_speed_n[i]) : 0.0);
  }
  // --walk: the mean forward speed of each segment's second half within --speed-tolerance (30 %)
  // of its command (0.1 m/s of standing still); exit code 3 otherwise.
  bool speed_ok = true;
  for (std::size_t i = 0; opt.walk && !fell && i < segments.size(); ++i) {
    if (seg_speed_n[i] == 0) continue;
    const Scalar v_mean = seg_speed_sum[i] / Scalar(seg_speed_n[i]), c = segments[i].speed;
    if (std::abs(v_mean - c) > (c != 0 ? opt.speed_tolerance * std::abs(c) : Scalar(0.1))) speed_ok = false;
  }
  // --check-estimate: the estimator's errors against MuJoCo's free joint over the run within the
  // aims of docs/estimation.md (velocity RMSE 0.05 m/s, tilt RMSE 0.5 deg, height RMSE 1 cm) and its
  // unobservable drift within 5 cm (x-y) and 1 deg (yaw); exit code 4 otherwise.
  bool estimate_ok = true;
  if (opt.check_estimate) {
    const double n_est = double(std::max<long>(1, est_n));
    estimate_ok = !opt.ground_truth && est_n > 0 && est_not_ok == 0 && std::sqrt(est_v_err2 / n_est) <= 0.05 &&
                  std::sqrt(est_tilt_err2 / n_est) * 180 / kPi <= 0.5 && std::sqrt(est_z_err2 / n_est) <= 0.01 &&
                  est_drift.head<2>().norm() <= 0.05 && std::abs(est_drift.z()) * 180 / kPi <= 1.0;
    std::printf("estimate check         %s (velocity RMSE <= 0.05 m/s, tilt RMSE <= 0.5 deg, height RMSE <= 10 mm, "
                "x-y drift <= 50 mm, |yaw drift| <= 1 deg, no estimator failure)\n",
                estimate_ok ? "passed" : "FAILED");
  }
  if (!speed_ok)
    std::printf("speed tracking         FAILED: a segment's mean speed is off its command by more than %.0f %% (0.1 m/s standing)\n",
                100 * opt.speed_tolerance);
  for (EventKind kind : {EventKind::Sagittal, EventKind::Coronal, EventKind::Drop}) {
    int n = 0;
    Scalar sp = 0, mp = 0, sv = 0, mv = 0, my = 0, J = 0;
    for (const EventResult& e : events)
      if (e.ev.kind == kind) {
        ++n;
        J = e.ev.impulse.norm();
        sp += e.max_pitch_dev;
        mp = std::max(mp, e.max_pitch_dev);
        sv += e.max_vx;
        mv = std::max(mv, e.max_vx);
        my = std::max(my, e.max_vy);
      }
    if (n == 0) continue;
    std::printf("%-8s x%-2d %5.1f N s  max pitch dev mean %.2f / max %.2f deg, max v_x mean %.3f / max %.3f m/s, "
                "max |v_y| %.3f m/s\n",
                to_string(kind), n, J, sp / n * deg, mp * deg, sv / n, mv, my);
  }

  // --- CSV logs ---------------------------------------------------------------------------------
  if (!opt.out_dir.empty()) {
    ::mkdir(opt.out_dir.c_str(), 0755);
    const std::string base = opt.out_dir + "/" + (std::string(R::name) == "biped" ? "" : std::string(R::name) + "_") + ctrl->name();
    if (FILE* f = std::fopen((base + "_log.csv").c_str(), "w")) {
      std::fprintf(f, "t,px,py,pz,px_ref,py_ref,pz_ref,roll,pitch,yaw,vx,vy,vz");
      for (const char* pre : {"tau_wbc", "tau_applied"})
        for (int i = 0; i < NA; ++i)
          std::fprintf(f, ",%s_%s", pre, model.names[std::size_t(hardware::actuated_body<Tree>[std::size_t(i)])]);
      for (int k = 0; k < Map::NS; ++k)
        std::fprintf(f, ",tau_serial_%s", model.names[std::size_t(Tree::bodyOfV(Map::serial_v[std::size_t(k)]))]);
      std::fprintf(f, ",tick_us,vmax_act,l_foot_x,l_foot_y,l_foot_z,r_foot_x,r_foot_y,r_foot_z,l_fx,l_fy,l_fz,r_fx,r_fy,r_fz,min_lambda_c,status,qp_status,fallback,motor_limit_exceeded,qp_iterations,safe_mode,event,mode,v_cmd,l_sole_x,l_sole_y,l_sole_z,r_sole_x,r_sole_y,r_sole_z,l_sole_ref_x,l_sole_ref_y,l_sole_ref_z,r_sole_ref_x,r_sole_ref_y,r_sole_ref_z,"
                      "l_ankle_q,l_ankle_v,l_ankle_q_ref,l_ankle_v_ref,r_ankle_q,r_ankle_v,r_ankle_q_ref,r_ankle_v_ref,"
                      "l_fx_ref,l_fy_ref,l_fz_ref,r_fx_ref,r_fy_ref,r_fz_ref,com_vx,com_vy,com_vz\n");
      for (const LogRow& w : log) {
        std::fprintf(f, "%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g", w.t, w.p[0], w.p[1], w.p[2],
                     w.p_ref[0], w.p_ref[1], w.p_ref[2], w.roll, w.pitch, w.yaw, w.vel[0], w.vel[1], w.vel[2]);
        for (int i = 0; i < NA; ++i) std::fprintf(f, ",%.5g", w.tau_wbc[i]);
        for (int i = 0; i < NA; ++i) std::fprintf(f, ",%.5g", w.tau_applied[i]);
        for (int k = 0; k < Map::NS; ++k) std::fprintf(f, ",%.5g", w.tau_serial[k]);
        std::fprintf(f, ",%.1f,%.4g", w.tick_us, w.vmax_act);
        for (int sd = 0; sd < 2; ++sd)
          for (int i = 0; i < 3; ++i) std::fprintf(f, ",%.7g", w.foot[sd][i]);
        for (int sd = 0; sd < 2; ++sd)
          for (int i = 0; i < 3; ++i) std::fprintf(f, ",%.5g", w.force[sd][i]);
        std::fprintf(f, ",%.5g", w.min_lambda_c);
        std::fprintf(f, ",%d,%d,%d,%d,%d,%d,%d,%d,%.4f", w.status, w.qp_status, w.fallback, w.motor_limit_exceeded,
                     w.qp_iterations, w.safe_mode, w.event, w.mode, w.v_cmd);
        for (const auto* a : {&w.sole, &w.sole_ref})
          for (int sd = 0; sd < 2; ++sd)
            for (int i = 0; i < 3; ++i) std::fprintf(f, ",%.6g", (*a)[sd][i]);
        for (int sd = 0; sd < 2; ++sd)
          for (int i = 0; i < 4; ++i) std::fprintf(f, ",%.7g", w.ankle[sd][i]);
        for (int sd = 0; sd < 2; ++sd)
          for (int i = 0; i < 3; ++i) std::fprintf(f, ",%.5g", w.force_ref[sd][i]);
        for (int i = 0; i < 3; ++i) std::fprintf(f, ",%.6g", w.com_vel[i]);
        std::fprintf(f, "\n");
      }
      std::fclose(f);
    }
    if (FILE* f = std::fopen((base + "_events.csv").c_str(), "w")) {
      std::fprintf(f, "index,kind,t,jx,jy,jz,max_pitch_dev_deg,max_vx,max_abs_vy,max_tick_us,fell\n");
      for (std::size_t i = 0; i < events.size(); ++i) {
        const EventResult& e = events[i];
        std::fprintf(f, "%zu,%s,%.3f,%.4g,%.4g,%.4g,%.4f,%.4f,%.4f,%.1f,%d\n", i + 1, to_string(e.ev.kind), e.ev.t,
                     e.ev.impulse.x(), e.ev.impulse.y(), e.ev.impulse.z(), e.max_pitch_dev * deg, e.max_vx, e.max_vy,
                     e.max_tick_us, e.fell ? 1 : 0);
      }
      std::fclose(f);
    }
    if (FILE* f = std::fopen((base + "_summary.csv").c_str(), "w")) {
      std::fprintf(f, "controller,fell,t_end,max_pitch_deg,max_roll_deg,max_vx,wbc_limit_ticks,max_tau_ratio,"
                      "drive_sat_ticks,not_ok_ticks,fallback_ticks,tick_median_us,tick_p99_us,tick_max_us\n");
      std::fprintf(f, "%s,%d,%.3f,%.4f,%.4f,%.4f,%ld,%.4f,%ld,%ld,%ld,%.1f,%.1f,%.1f\n", ctrl->name(), fell ? 1 : 0,
                   fell ? t_fall : sched.end, max_pitch * deg, max_roll * deg, max_vx, wbc_limit_ticks, max_tau_ratio,
                   drive_sat_ticks, qp_failures, fallback_ticks, med, p99, mx);
      std::fclose(f);
    }
    if (FILE* f = std::fopen((opt.out_dir + "/limits.csv").c_str(), "w")) {  // for the plots
      std::fprintf(f, "joint,limit\n");
      for (int i = 0; i < NA; ++i)
        std::fprintf(f, "%s,%.6g\n", model.names[std::size_t(hardware::actuated_body<Tree>[std::size_t(i)])],
                     effort[i]);
      // DMC's serial torque box of the loop-driven joints (wbc/serial_model.hpp)
      static Model<wbc::SerialTree_t<Loops>> serial;
      if (wbc::makeSerialModel<D>(model, loops, data, ld, neutral(model), serial))
        for (int k = 0; k < Map::NS; ++k) {
          const int kv = Map::serial_v[std::size_t(k)], b = Tree::bodyOfV(kv);
          const int sb = wbc::SerialTree<Loops>::full_to_serial[std::size_t(b)];
          std::fprintf(f, "%s,%.6g\n", model.names[std::size_t(b)],
                       serial.effortLimit[wbc::SerialTree_t<Loops>::idx_v[std::size_t(sb)] + kv - Tree::idx_v[std::size_t(b)]]);
        }
      std::fclose(f);
    }
    if (!est_log.empty())
      if (FILE* f = std::fopen((base + "_estimate.csv").c_str(), "w")) {
        std::fprintf(f, "t,vx,vy,vz,vx_est,vy_est,vz_est,roll,pitch,roll_est,pitch_est,z,z_est,xy_drift,yaw_drift\n");
        for (const auto& row : est_log) {
          for (std::size_t c = 0; c < row.size(); ++c) std::fprintf(f, c ? ",%.7g" : "%.4f", double(row[c]));
          std::fprintf(f, "\n");
        }
        std::fclose(f);
      }
    std::printf("logs: %s_{log,events,summary%s}.csv, %s/limits.csv\n", base.c_str(), est_log.empty() ? "" : ",estimate",
                opt.out_dir.c_str());
  }
  if (renderer)
    std::printf("render                 %ld frames (%g per second, %dx%d) in %s; GIF: /usr/bin/python3 scripts/frames_to_gif.py %s out.gif\n",
                frames, opt.render_fps, render_settings.width, render_settings.height, opt.render_dir.c_str(),
                opt.render_dir.c_str());
  return fell ? 1 : (!speed_ok ? 3 : (!estimate_ok ? 4 : 0));
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) {
    std::fprintf(stderr, "usage: biped_sim [--robot biped|humanoid] [--controller rd|fd|dmc] [--duration S] [--out DIR] "
                         "[--no-disturbances] [--quick] [--drop-height M]\n");
    return 2;
  }
  if (opt.robot == "biped") return run<sim::bipedRobot>(opt);
  if (opt.robot == "humanoid") return run<sim::humanoidRobot>(opt);
  std::fprintf(stderr, "unknown robot %s\n", opt.robot.c_str());
  return 2;
}
