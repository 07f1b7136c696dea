#pragma once
/// @file biped_wbc.hpp
/// The three controllers of the paper on the reference biped:
///   BipedWbc<Formulation::FD>  FD-WBC (Sovukluk et al. / Sec. IV-B), ξ = [v̇ (34), λ_l (12), λ_c]
///   BipedWbc<Formulation::RD>  RD-WBC (Sec. IV-C), ξ = [v̇_bs (18), λ_l (12), λ_c], parallel v̇ ≡ 0
///   BipedDmc                   DMC (Fig. 3): serial WBC on the serial model, then the ankle
///                              pitch/roll torques mapped to motor torques, τ_motor = J⁻ᵀ τ_serial
/// Each holds one PhaseProblem per contact phase (DS, LS, RS, NS: every size fixed at compile
/// time, Table V) and picks the phase at run time from the references.
///
/// A failure of a lower-priority HQP level (>= 1) is not fatal: the tick returns
/// WbcStatus::Degraded with the torques of the levels above it (level 0 — dynamics, contacts,
/// torque and friction limits — still holds).
/// Safe fallback (WbcOutput::fallback): on non-finite input, a failed level 0 or non-finite torques the
/// tick returns a failure status and the last good torques, held for
/// WbcSettings::fallback_hold_ticks ticks, then zero torques. Output torques are always finite and
/// clamped to the motor limits; the caller's joint-level PD (the drives) keeps the robot damped.
///
/// The controllers are large (one HQP per phase): create them once, static or as members.
#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped_loops.hpp"
#include "spwbc/robots/biped_serial.hpp"
#include "spwbc/wbc/phase_problem.hpp"
#include "spwbc/wbc/status.hpp"

namespace spwbc::robots {

using wbc::ContactPhase;
using wbc::Formulation;
using wbc::WbcReferences;
using wbc::WbcSettings;
using wbc::WbcStatus;

/// Result of one controller tick.
struct WbcOutput {
  WbcStatus status = WbcStatus::Ok;
  bool fallback = false;                  ///< torques are the fallback, not this tick's solution
  ContactPhase phase = ContactPhase::DS;
  Vec<12> tau = Vec<12>::Zero();          ///< motor torques, order BipedTree::actuated_v
  Vec<12> tau_serial = Vec<12>::Zero();   ///< DMC only: serial WBC torques (hips, knee, ankle p/r)
  Vec<34> vdot = Vec<34>::Zero();         ///< v̇* (full model; RD: zeros at the parallel DoFs)
  Vec<12> lambda_l = Vec<12>::Zero();     ///< loop forces (FD, RD)
  Force wrench[2] = {Force::Zero(), Force::Zero()};  ///< contact wrenches about the sole centres
  qp::QpStatus qp_status = qp::QpStatus::NotSolved;
  int qp_iterations = 0;
};

namespace detail {

/// Fills the parts of WbcKinematics that need no loops: H, C + g, body and foot Jacobians and
/// bias terms, sole vertices. Feet are bodies foot[0], foot[1]; the body is body 0.
template <class Tree, class Kin>
void fillTreeKinematics(const Model<Tree>& model, Data<Tree>& data, const Vec<Tree::NQ>& q, const Vec<Tree::NV>& v,
                        const int foot[2], const BipedGeometry& geo, Kin& k) {
  k.H = crba(model, data, q);  // also data.oMi, data.J
  getFrameJacobian(model, data, 0, SE3(), ReferenceFrame::LocalWorldAligned, k.Jbody);
  k.body = data.oMi[0];
  Vector3 sole_c = Vector3::Zero();
  for (const auto& x : geo.foot_vertices) sole_c += 0.25 * x;
  for (int s = 0; s < 2; ++s) {
    const auto sd = std::size_t(s);
    getFrameJacobian(model, data, foot[s], SE3(), ReferenceFrame::LocalWorldAligned, k.Jfoot[sd]);
    k.foot[sd] = data.oMi[std::size_t(foot[s])];
    k.sole_center[sd] = k.foot[sd].actPoint(sole_c);
    for (int i = 0; i < 4; ++i) {
      getPointJacobian(model, data, foot[s], geo.foot_vertices[i], k.Jvert[sd][std::size_t(i)]);
      k.pvert[sd][std::size_t(i)] = k.foot[sd].actPoint(geo.foot_vertices[i]);
    }
    k.foot_twist[sd] = k.Jfoot[sd] * v;
  }
  k.body_twist = k.Jbody * v;
  k.nle = nonLinearEffects(model, data, q, v);
  computeBiasAccelerations(model, data, q, v);
  k.dJv_body = frameBiasAcceleration(model, data, 0, SE3(), ReferenceFrame::LocalWorldAligned);
  for (int s = 0; s < 2; ++s)
    k.dJv_foot[std::size_t(s)] = frameBiasAcceleration(model, data, foot[s], SE3(), ReferenceFrame::LocalWorldAligned);
}

template <class V>
bool allFinite(const V& x) {
  return x.allFinite();
}
inline bool referencesFinite(const WbcReferences& r) {
  bool ok = r.body.R.allFinite() && r.body.p.allFinite() && r.body.twist.allFinite() && r.body.accel.allFinite();
  for (int s = 0; s < 2; ++s)
    ok = ok && r.foot[s].R.allFinite() && r.foot[s].p.allFinite() && r.foot[s].twist.allFinite() &&
         r.foot[s].accel.allFinite() && r.wrench[s].allFinite();
  return ok;
}

/// Shared fallback bookkeeping: hold the last good torques for a while, then zero.
struct Fallback {
  Vec<12> last = Vec<12>::Zero();
  int age = 1 << 20;
  void good(const Vec<12>& tau) {
    last = tau;
    age = 0;
  }
  void apply(WbcOutput& out, WbcStatus s, int hold) {
    out.status = s;
    out.fallback = true;
    ++age;
    if (age <= hold) out.tau = last; else out.tau.setZero();
  }
};

template <class Problem, class Kin>
void copySolution(const Problem& pb, const Kin&, WbcOutput& out) {
  out.qp_status = pb.status;
  out.qp_iterations = pb.hqp.totalIterations();
  for (int s = 0; s < 2; ++s) out.wrench[s] = pb.foot_wrench[std::size_t(s)];
}

}  // namespace detail

/// FD-WBC or RD-WBC on the reference biped.
template <Formulation F>
class BipedWbc {
  static_assert(F == Formulation::FD || F == Formulation::RD);

 public:
  template <ContactPhase P>
  using Problem = wbc::PhaseProblem<BipedTree, BipedLoops::NC, P, F>;
  using Kin = wbc::WbcKinematics<BipedTree::NV, BipedLoops::NC>;

  WbcSettings settings;
  Problem<ContactPhase::DS> ds;
  Problem<ContactPhase::LS> ls;
  Problem<ContactPhase::RS> rs;
  Problem<ContactPhase::NS> ns;
  Kin kin;              ///< the last tick's model quantities
  BipedData data;
  BipedLoopData loop_data;

  BipedWbc(const BipedModel& model, const BipedLoopModel& loops)
      : model_(model), loops_(loops), geo_(bipedGeometry()) {
    for (int i = 0; i < 12; ++i) tau_hi_(i) = model.effortLimit(BipedTree::actuated_v[std::size_t(i)]);
    tau_lo_ = -tau_hi_;
  }

  /// Model quantities of one tick (dynamics, Jacobians, loops; γ only for FD).
  void computeKinematics(const Vec<39>& q, const Vec<34>& v) {
    detail::fillTreeKinematics(model_, data, q, v, BipedBodies::foot, geo_, kin);
    // crba left data.oMi/data.J at q; computeBiasAccelerations recomputed oMi at q as well.
    computeLoopJacobian(model_, data, loops_, loop_data);
    kin.Jl = loop_data.J;
    if constexpr (F == Formulation::FD) computeJdt();
  }
  /// γ of eq. 6 (the JDT of Table V), after computeKinematics' bias accelerations.
  void computeJdt() {
    computeLoopBias(model_, data, loops_, loop_data);
    kin.gamma = loop_data.gamma;
  }

  /// One control tick: model quantities, the phase's task stack, HQP, torques (eq. 16).
  WbcStatus tick(const Vec<39>& q, const Vec<34>& v, const WbcReferences& ref, WbcOutput& out) {
    out.phase = ref.phase;
    out.fallback = false;
    if (!q.allFinite() || !v.allFinite() || !detail::referencesFinite(ref)) {
      fallback_.apply(out, WbcStatus::NonFiniteInput, settings.fallback_hold_ticks);
      return out.status;
    }
    computeKinematics(q, v);
    switch (ref.phase) {
      case ContactPhase::DS: return solvePhase(ds, ref, out);
      case ContactPhase::LS: return solvePhase(ls, ref, out);
      case ContactPhase::RS: return solvePhase(rs, ref, out);
      case ContactPhase::NS: default: return solvePhase(ns, ref, out);
    }
  }

  const Vec<12>& torqueLimit() const { return tau_hi_; }

 private:
  const BipedModel& model_;
  const BipedLoopModel& loops_;
  BipedGeometry geo_;
  Vec<12> tau_lo_, tau_hi_;
  detail::Fallback fallback_;

  template <class Pb>
  WbcStatus solvePhase(Pb& pb, const WbcReferences& ref, WbcOutput& out) {
    pb.solve(kin, ref, settings, tau_lo_, tau_hi_, geo_.friction);
    detail::copySolution(pb, kin, out);
    const bool degraded = pb.status != qp::QpStatus::Optimal && pb.hqp.failedLevel() >= 1;
    if (pb.status != qp::QpStatus::Optimal && !degraded) {
      fallback_.apply(out, WbcStatus::QpFailed, settings.fallback_hold_ticks);
      return out.status;
    }
    if (!pb.tau.allFinite()) {
      fallback_.apply(out, WbcStatus::NonFiniteOutput, settings.fallback_hold_ticks);
      return out.status;
    }
    out.tau = pb.tau.cwiseMax(tau_lo_).cwiseMin(tau_hi_);
    out.vdot = pb.vdot;
    out.lambda_l = pb.lambda_l;
    out.status = degraded ? WbcStatus::Degraded : WbcStatus::Ok;
    fallback_.good(out.tau);
    return out.status;
  }
};

using BipedFdWbc = BipedWbc<Formulation::FD>;
using BipedRdWbc = BipedWbc<Formulation::RD>;

/// DMC (Fig. 3): the serial WBC on the serial model, then the ankle torques mapped to the motors
/// through the mechanism Jacobian (closed form, loops/ankle_2rss1u.hpp): τ_motor = J⁻ᵀ τ_serial.
/// Only the serial torques are bounded (by serialAnkleTorqueBox for the ankles), so the mapped
/// motor torques can exceed the motor limits (Fig. 7); WbcOutput::tau holds them unclamped and
/// `motor_limit_exceeded` says so; the drives clamp.
template <class Unused = void>  // a template so that including this header instantiates nothing
class BipedDmcT {
 public:
  template <ContactPhase P>
  using Problem = wbc::PhaseProblem<SerialBipedTree, 0, P, Formulation::Serial>;
  using Kin = wbc::WbcKinematics<SerialBipedTree::NV, 0>;

  WbcSettings settings;
  Problem<ContactPhase::DS> ds;
  Problem<ContactPhase::LS> ls;
  Problem<ContactPhase::RS> rs;
  Problem<ContactPhase::NS> ns;
  Kin kin;
  SerialBipedData data;
  bool motor_limit_exceeded = false;

  explicit BipedDmcT(const BipedModel& model)
      : ankle_geo_{bipedAnkleGeometry(0, model), bipedAnkleGeometry(1, model)},
        serial_(makeSerialBipedModel(model, ankle_geo_)),
        closed_form_{Ankle2RSS1UClosedForm(ankle_geo_[0]), Ankle2RSS1UClosedForm(ankle_geo_[1])},
        geo_(bipedGeometry()) {
    for (int i = 0; i < 12; ++i) {
      tau_hi_(i) = serial_.effortLimit(SerialBipedTree::actuated_v[std::size_t(i)]);
      motor_hi_(i) = model.effortLimit(BipedTree::actuated_v[std::size_t(i)]);
    }
    tau_lo_ = -tau_hi_;
  }

  const SerialBipedModel& serialModel() const { return serial_; }

  WbcStatus tick(const Vec<39>& q, const Vec<34>& v, const WbcReferences& ref, WbcOutput& out) {
    out.phase = ref.phase;
    out.fallback = false;
    motor_limit_exceeded = false;
    if (!q.allFinite() || !v.allFinite() || !detail::referencesFinite(ref)) {
      fallback_.apply(out, WbcStatus::NonFiniteInput, settings.fallback_hold_ticks);
      return out.status;
    }
    serialState(q, v, qs_, vs_);
    static constexpr int foot[2] = {6, 12};
    detail::fillTreeKinematics(serial_, data, qs_, vs_, foot, geo_, kin);
    switch (ref.phase) {
      case ContactPhase::DS: return solvePhase(ds, q, ref, out);
      case ContactPhase::LS: return solvePhase(ls, q, ref, out);
      case ContactPhase::RS: return solvePhase(rs, q, ref, out);
      case ContactPhase::NS: default: return solvePhase(ns, q, ref, out);
    }
  }

 private:
  Ankle2RSS1UGeometry ankle_geo_[2];
  SerialBipedModel serial_;
  Ankle2RSS1UClosedForm closed_form_[2];
  BipedGeometry geo_;
  Vec<12> tau_lo_, tau_hi_, motor_hi_;
  Vec<SerialBipedTree::NQ> qs_;
  Vec<SerialBipedTree::NV> vs_;
  detail::Fallback fallback_;

  template <class Pb>
  WbcStatus solvePhase(Pb& pb, const Vec<39>& q, const WbcReferences& ref, WbcOutput& out) {
    pb.solve(kin, ref, settings, tau_lo_, tau_hi_, geo_.friction);
    detail::copySolution(pb, kin, out);
    const bool degraded = pb.status != qp::QpStatus::Optimal && pb.hqp.failedLevel() >= 1;
    if (pb.status != qp::QpStatus::Optimal && !degraded) {
      fallback_.apply(out, WbcStatus::QpFailed, settings.fallback_hold_ticks);
      return out.status;
    }
    out.tau_serial = pb.tau;
    // serial actuated order per leg: hip yaw, roll, pitch, knee, ankle pitch, roll;
    // motor order per leg: hip yaw, roll, pitch, knee, motor a, motor b (same positions 0..3).
    Vec<12> tau_m;
    for (int s = 0; s < 2; ++s) {
      for (int j = 0; j < 4; ++j) tau_m(6 * s + j) = pb.tau(6 * s + j);
      const Scalar pitch = q[BipedAnkleIndex::q_pitch(s)], roll = q[BipedAnkleIndex::q_roll(s)];
      Eigen::Matrix<Scalar, 2, 1> theta(q[BipedAnkleIndex::q_motor_a(s)], q[BipedAnkleIndex::q_motor_b(s)]);
      Eigen::Matrix<Scalar, 2, 1> ts(pb.tau(6 * s + 4), pb.tau(6 * s + 5)), tm;
      if (!closed_form_[s].motorTorques(pitch, roll, theta, ts, tm)) {
        fallback_.apply(out, WbcStatus::MappingFailed, settings.fallback_hold_ticks);
        return out.status;
      }
      tau_m(6 * s + 4) = tm(0);
      tau_m(6 * s + 5) = tm(1);
    }
    if (!tau_m.allFinite()) {
      fallback_.apply(out, WbcStatus::NonFiniteOutput, settings.fallback_hold_ticks);
      return out.status;
    }
    motor_limit_exceeded = (tau_m.cwiseAbs() - motor_hi_).maxCoeff() > 1e-9;
    out.tau = tau_m;
    out.vdot.setZero();
    for (int i = 0; i < 13; ++i) {
      const int nv = SerialBipedTree::nvs[std::size_t(i)];
      for (int k = 0; k < nv; ++k)
        out.vdot(BipedTree::idx_v[std::size_t(kSerialToBiped[i])] + k) = pb.vdot(SerialBipedTree::idx_v[std::size_t(i)] + k);
    }
    out.lambda_l.setZero();
    out.status = degraded ? WbcStatus::Degraded : WbcStatus::Ok;
    fallback_.good(out.tau.cwiseMax(-motor_hi_).cwiseMin(motor_hi_));
    return out.status;
  }
};

using BipedDmc = BipedDmcT<>;

}  // namespace spwbc::robots
