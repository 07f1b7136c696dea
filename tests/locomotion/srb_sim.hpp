#pragma once
// Test-side reference: the nonlinear single-rigid-body dynamics (Newton-Euler with the full
// rotation, the world inertia R I Rᵀ and the gyroscopic term), integrated with RK4. Written
// independently of centroidal_mpc.hpp (which uses the linearised, yaw-only model M1-M4).
#include "spwbc/locomotion/planner.hpp"
#include "spwbc/spatial.hpp"

#include <array>

namespace spwbc::test {

struct SrbState {
  Matrix3 R = Matrix3::Identity();
  Vector3 c = Vector3::Zero();
  Vector3 w = Vector3::Zero();  // world
  Vector3 v = Vector3::Zero();
};

/// Feet: sole centres p_i, wrenches [n_i; f_i] about p_i, world axes (active[i] false: ignored).
struct SrbContacts {
  std::array<Vector3, 2> p{};
  std::array<Force, 2> u{};
  std::array<bool, 2> active{};
};

inline void srbDerivative(const locomotion::SrbModel& m, const SrbState& x, const SrbContacts& k, Vector3& wdot,
                          Vector3& vdot) {
  Vector3 f = Vector3::Zero(), tau = Vector3::Zero();
  for (int i = 0; i < 2; ++i) {
    if (!k.active[std::size_t(i)]) continue;
    const Force& u = k.u[std::size_t(i)];
    f += u.tail<3>();
    tau += u.head<3>() + (k.p[std::size_t(i)] - x.c).cross(Vector3(u.tail<3>()));
  }
  const Matrix3 Iw = x.R * m.inertia * x.R.transpose();
  wdot = Iw.inverse() * (tau - x.w.cross(Iw * x.w));
  vdot = f / m.mass + m.gravity;
}

/// RK4 step of length h (rotation integrated on SO(3) with exp3 of the RK4 angular increment).
inline void srbStep(const locomotion::SrbModel& m, SrbState& x, const SrbContacts& k, Scalar h) {
  auto eval = [&](const SrbState& s, Vector3& dc, Vector3& dth, Vector3& dw, Vector3& dv) {
    dc = s.v;
    dth = s.w;
    srbDerivative(m, s, k, dw, dv);
  };
  Vector3 c1, t1, w1, v1, c2, t2, w2, v2, c3, t3, w3, v3, c4, t4, w4, v4;
  eval(x, c1, t1, w1, v1);
  SrbState s = x;
  s.c = x.c + 0.5 * h * c1; s.R = exp3(0.5 * h * t1) * x.R; s.w = x.w + 0.5 * h * w1; s.v = x.v + 0.5 * h * v1;
  eval(s, c2, t2, w2, v2);
  s.c = x.c + 0.5 * h * c2; s.R = exp3(0.5 * h * t2) * x.R; s.w = x.w + 0.5 * h * w2; s.v = x.v + 0.5 * h * v2;
  eval(s, c3, t3, w3, v3);
  s.c = x.c + h * c3; s.R = exp3(h * t3) * x.R; s.w = x.w + h * w3; s.v = x.v + h * v3;
  eval(s, c4, t4, w4, v4);
  x.c += h / 6 * (c1 + 2 * c2 + 2 * c3 + c4);
  x.R = exp3(h / 6 * (t1 + 2 * t2 + 2 * t3 + t4)) * x.R;
  x.w += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4);
  x.v += h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
}

/// The WBC's inputs of one tick.
using PlannerRefs = locomotion::PlannerReferences;

/// Closed loop: the planner at 1 kHz on the nonlinear SRB; stance feet stay where they landed
/// (the swing target at touchdown), swing feet follow their reference exactly (an ideal WBC).
template <int N>
struct SrbClosedLoop {
  locomotion::LocomotionPlanner<N> planner;
  SrbState x;
  locomotion::LocomotionMeasurement m;
  PlannerRefs refs;
  Vector3 stance[2];
  int fallbacks = 0;
  locomotion::PlannerStatus last;
  Vector3 external_force = Vector3::Zero();  ///< applied at the CoM besides the feet (world) [N]

  /// Standing start of a 60 kg SRB, CoM at 0.85 m over soles at (0.03, +-0.1, 0), the whole
  /// stance turned by `yaw` about the vertical through the CoM, the planner's default settings
  /// (the loop is shared by the tests: each sets what it needs after start()).
  void start(Scalar yaw = 0.0) {
    planner.settings = locomotion::PlannerSettings{};
    planner.mpc.model.mass = 60.0;
    planner.mpc.model.inertia = Vector3(3.0, 2.6, 0.8).asDiagonal();
    planner.mpc.model.com_in_body = Vector3(0, 0, -0.05);
    x = SrbState{};
    x.c = Vector3(0.03, 0, 0.85);
    x.R = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
    for (int s = 0; s < 2; ++s)
      stance[s] = Vector3(0.03, 0, 0) + x.R * Vector3(0, s == 0 ? 0.1 : -0.1, 0);
    fallbacks = 0;
    external_force.setZero();
    measure();
    planner.reset(m);
  }
  void measure() {
    m.R = x.R;
    m.p = x.c - x.R * planner.mpc.model.com_in_body;
    m.omega = x.w;
    m.pdot = x.v - x.w.cross(x.R * planner.mpc.model.com_in_body);
    for (int s = 0; s < 2; ++s) {
      m.sole[s] = planner.schedule.inContact(s) ? stance[s] : refs.foot[s].p;
      m.sole_yaw[s] = std::atan2(x.R(1, 0), x.R(0, 0));
    }
  }
  void tick(const locomotion::LocomotionCommand& cmd, Scalar dt = 1e-3) {
    const bool was[2] = {planner.schedule.inContact(0), planner.schedule.inContact(1)};
    last = planner.update(dt, cmd, m, refs);
    fallbacks += last.mpc != locomotion::MpcStatus::Optimal;
    SrbContacts con;
    for (int s = 0; s < 2; ++s) {
      const bool c = planner.schedule.inContact(s);
      if (c && !was[s]) stance[s] = planner.swing(s).p1;
      con.active[std::size_t(s)] = c;
      con.p[std::size_t(s)] = stance[s];
      con.u[std::size_t(s)] = refs.wrench[s];
    }
    srbStep(planner.mpc.model, x, con, dt);
    x.v += dt / planner.mpc.model.mass * external_force;  // a force the planner does not model
    measure();
  }
};

}  // namespace spwbc::test
