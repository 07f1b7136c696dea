// A loop that runs through the serial chain with a non-unit, configuration-dependent transmission,
// in the whole-body controllers. tests/codegen/fourbar_knee.xml: a floating-base leg whose knee (a
// passive serial joint) is driven by a motor on the thigh through a general planar four-bar
// (crank 60 mm, coupler 111 mm, shank arm 40 mm: crank rate / knee rate 0.56…0.70, not constant).
// Its header is generated from the MJCF; the description is written as a user would. Checked
// against things we did not write:
//   - the four-bar's transmission from the MuJoCo joint anchors by the rigid-coupler condition
//     (v_C − v_S)·(C − S) = 0, against spwbc's SPIK velocity solve (eq. 8);
//   - MuJoCo's mj_fullM, qfrc_bias, efc_J of the <connect> and mj_jacSite of the sole on the same
//     states (through the one state map, examples/sim/mujoco_state.hpp);
//   - FD-WBC and RD-WBC solutions against MuJoCo's equation of motion, H_mj v̇_mj + qfrc_bias =
//     τ + efc_Jᵀ(·) + J_soleᵀ W, with every term taken from MuJoCo and the controllers' v̇, motor
//     torques, loop forces and sole wrench; FD's v̇ against MuJoCo's loop acceleration
//     efc_J v̇_mj + J̇ v_mj = 0 (J̇ by central differences of efc_J along the motion);
//   - DMC's motor torque: the serial knee torque divided by the analytic transmission.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fourbar_knee.hpp"
#include "mujoco_state.hpp"
#include "spwbc/loops/solvers.hpp"
#include "spwbc/wbc/controller.hpp"
#include "spwbc/wbc/hold_references.hpp"
#include "test_utils.hpp"

namespace {
using namespace spwbc;
using spwbc::test::WorstError;
namespace fk = fourbar_knee;
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using VecX = Eigen::VectorXd;

struct FourBarKneeLeg {
  using Tree = fk::Tree;
  using Loops = fk::Loops;
  using B = fk::Bodies;
  using Frames = wbc::FrameList<wbc::Frame<B::pelvis>, wbc::Frame<B::foot>>;
  using Contacts = wbc::ContactList<wbc::PolygonContact<1, 4>>;
  using Modes = wbc::ModeList<wbc::ContactMode<true>, wbc::ContactMode<false>>;  // stance, flight
};
using Stack = wbc::TableIStack<0>;
using Tree = fk::Tree;
using B = fk::Bodies;
constexpr int NQ = Tree::NQ, NV = Tree::NV, NA = Tree::NV_ACTUATED;
constexpr int kKnee = Tree::idx_v[B::shank], kMotor = Tree::idx_v[B::knee_motor];
constexpr int kKneeQ = Tree::idx_q[B::shank];
static_assert(Tree::actuations[B::shank] == Actuation::Passive && Tree::mechanisms[B::shank] == Mechanism::Serial,
              "the knee is a passive serial joint: the four-bar drives it");
static_assert(Tree::mechanisms[B::knee_motor] == Mechanism::Parallel && Tree::NV_ACTUATED == 3);

wbc::RobotParameters<FourBarKneeLeg> parameters() {
  const auto frames = fk::makeFrames();
  const auto& sole = frames[std::size_t(fk::Frames::sole)];
  const auto poly = fk::makeContactPolygons()[std::size_t(fk::Contacts::foot)];
  EXPECT_EQ(sole.body, B::foot);
  EXPECT_EQ(poly.body, B::foot);
  wbc::RobotParameters<FourBarKneeLeg> p;
  p.frame_name = {"pelvis", "sole"};
  p.frame_placement[1] = sole.placement;
  for (int i = 0; i < poly.n; ++i)
    p.vertices[0][std::size_t(i)] = sole.placement.R.transpose() * (poly.vertices[std::size_t(i)] - sole.placement.p);
  p.friction[0] = 0.8;
  return p;
}

/// MuJoCo on the same file, equality rows only (no contacts), dense efc_J.
struct Mujoco {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  sim::MujocoStateMap<Tree> map;
  int sole = -1;
  std::string error;
  Mujoco() {
    char err[1000] = "";
    m = mj_loadXML((std::string(SPWBC_SOURCE_DIR) + "/tests/codegen/fourbar_knee.xml").c_str(), nullptr, err, sizeof(err));
    if (!m) {
      error = err;
      return;
    }
    m->opt.jacobian = mjJAC_DENSE;
    m->opt.disableflags |= mjDSBL_CONTACT;
    d = mj_makeData(m);
    if (!map.template initFromIndex<fk::MujocoIndex>(m, &error)) return;
    sole = mj_name2id(m, mjOBJ_SITE, "sole");
  }
  ~Mujoco() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  bool ok() const { return m && d && error.empty() && sole >= 0; }
  /// The first of the <connect>'s three constraint rows at the state last forwarded (-1: none).
  int loopRow() const {
    for (int r = 0; r < d->nefc; ++r)
      if (d->efc_type[r] == mjCNSTR_EQUALITY && d->efc_id[r] == fk::MujocoIndex::equality[0]) return r;
    return -1;
  }
  /// The three rows of the <connect> in efc_J (MuJoCo dof order), at the state last forwarded.
  MatX loopRows() const {
    MatX J(3, m->nv);
    const int r0 = loopRow();
    EXPECT_GE(r0, 0);
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < m->nv; ++j) J(k, j) = r0 < 0 ? 0.0 : d->efc_J[std::size_t((r0 + k) * m->nv + j)];
    return J;
  }
  void forward(const Vec<NQ>& q, const Vec<NV>& v) {
    map.toMujoco(q, v, d);
    mj_forward(m, d);
  }
};

/// Crank rate / knee rate of the four-bar from MuJoCo's world joint anchors at the forwarded state
/// (motor pivot M, coupler pivot C, knee pivot K, closure point S on the coupler): with both
/// pivots turning about the common axis a relative to the thigh, the rigid coupler gives
/// θ̇_m (a × (C − M))·(C − S) = θ̇_k (a × (S − K))·(C − S).
double analyticTransmission(const Mujoco& mj) {
  auto anchor = [&](int body) {
    const int j = mj.map.joint(body);
    return Vector3(mj.d->xanchor[3 * j], mj.d->xanchor[3 * j + 1], mj.d->xanchor[3 * j + 2]);
  };
  const Vector3 M = anchor(B::knee_motor), C = anchor(B::knee_coupler), K = anchor(B::shank);
  const int j = mj.map.joint(B::shank);
  const Vector3 a(mj.d->xaxis[3 * j], mj.d->xaxis[3 * j + 1], mj.d->xaxis[3 * j + 2]);
  // S: the connect's anchor (body1 = coupler frame) in world
  const int bc = mj.map.body(B::knee_coupler);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rc(mj.d->xmat + 9 * bc);
  const Vector3 pc(mj.d->xpos[3 * bc], mj.d->xpos[3 * bc + 1], mj.d->xpos[3 * bc + 2]);
  const mjtNum* anchor1 = mj.m->eq_data + mjNEQDATA * fk::MujocoIndex::equality[0];
  const Vector3 S = pc + Rc * Vector3(anchor1[0], anchor1[1], anchor1[2]);
  const Vector3 cs = C - S;
  return a.cross(S - K).dot(cs) / a.cross(C - M).dot(cs);
}

/// A crouched stance: hip −θ/2, knee θ, ankle −θ/2 (foot flat, hip above ankle), motor and coupler
/// by SPIK (eq. 7), the base at 0.9 m turned by (roll, pitch, yaw).
bool stance(const fk::Model& model, fk::Data& data, const fk::LoopModel& lm, double knee, const Vector3& rpy,
            const Vector3& joint_offsets, Vec<NQ>& q) {
  q = fk::referenceConfiguration();
  const Quaternion Q = Eigen::AngleAxisd(rpy.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vector3::UnitY()) *
                       Eigen::AngleAxisd(rpy.x(), Vector3::UnitX());
  q.segment<3>(0) = Vector3(0, 0, 0.9);
  q.segment<4>(3) = Q.coeffs();
  q[Tree::idx_q[B::thigh]] = -0.5 * knee + joint_offsets[0];
  q[kKneeQ] = knee + joint_offsets[1];
  q[Tree::idx_q[B::foot]] = -0.5 * knee + joint_offsets[2];
  fk::LoopData ld;
  return solveInversePosition(model, data, lm, ld, q).ok();
}

class FourBarKnee : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(mj.ok()) << mj.error; }
  const fk::Model model = fk::makeModel();
  const fk::LoopModel lm = fk::makeLoopModel(model);
  const wbc::RobotParameters<FourBarKneeLeg> params = parameters();
  fk::Data data;
  Mujoco mj;
};

TEST_F(FourBarKnee, TransmissionIsNotUnitAndSpikFollowsTheGeometry) {
  // SPIK (eq. 7, 8) on the knee targets against MuJoCo: the connect closes (efc_pos) and the
  // motor rate per knee rate is the four-bar's, at every knee angle of the range.
  WorstError wClose("fourbar knee: MuJoCo |efc_pos| after SPIK [m]"),
      wRatio("fourbar knee: SPIK crank/knee rate vs the four-bar's");
  double lo = 1e9, hi = -1e9;
  for (double knee = 0.05; knee <= 1.45; knee += 0.1) {
    Vec<NQ> q;
    ASSERT_TRUE(stance(model, data, lm, knee, Vector3::Zero(), Vector3::Zero(), q)) << knee;
    EXPECT_NEAR(q[kKneeQ], knee, 1e-15);  // SPIK never moves its targets
    Vec<NV> v = Vec<NV>::Zero();
    v[kKnee] = 1.0;
    fk::LoopData ld;
    ASSERT_TRUE(solveInverseVelocity(model, data, lm, ld, q, v).ok());
    mj.forward(q, Vec<NV>::Zero());
    const int r0 = mj.loopRow();
    ASSERT_GE(r0, 0);
    for (int k = 0; k < 3; ++k) wClose.add(std::abs(mj.d->efc_pos[r0 + k]));
    const double r = analyticTransmission(mj);
    wRatio.add(std::abs(v[kMotor] - r));
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  std::printf("[ measured ] crank rate / knee rate over the knee range: %.4f … %.4f\n", lo, hi);
  // The point of the model: far from a unit (parallelogram) ratio, and not constant.
  EXPECT_LT(hi, 0.8);
  EXPECT_GT(hi - lo, 0.1);
  // measured: closure 8.0e-13 m (SPIK stops at ‖φ‖∞ ≤ 1e-12), rates 1.3e-12 (the same residual
  // through the rate solve): 10x
  EXPECT_LT(wClose.value(), 1e-11);
  EXPECT_LT(wRatio.value(), 1e-11);
}

/// One tick's state: a stance near the hold configuration, random base velocity and serial joint
/// rates, the parallel rates by SPIK so that J_l v = 0.
struct State {
  Vec<NQ> q, q_hold;  ///< the state, and the unperturbed stance the hold references are taken at
  Vec<NV> v;
};
std::vector<State> states(const fk::Model& model, fk::Data& data, const fk::LoopModel& lm) {
  std::mt19937 rng(spwbc::test::kSeed + 47);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<State> s;
  for (int k = 0; k < 12; ++k) {
    State x;
    const double knee = 0.4 + 0.08 * k;
    const Vector3 rpy = k == 0 ? Vector3::Zero() : Vector3(0.05 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
    const Vector3 dq = k == 0 ? Vector3::Zero() : Vector3(0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng));
    EXPECT_TRUE(stance(model, data, lm, knee, rpy, dq, x.q));
    EXPECT_TRUE(stance(model, data, lm, knee, Vector3::Zero(), Vector3::Zero(), x.q_hold));
    x.v.setZero();
    if (k > 0) {
      for (int i = 0; i < 6; ++i) x.v[i] = 0.3 * u(rng);
      for (int b : {int(B::thigh), int(B::shank), int(B::foot)}) x.v[Tree::idx_v[std::size_t(b)]] = 1.0 * u(rng);
      fk::LoopData ld;
      EXPECT_TRUE(solveInverseVelocity(model, data, lm, ld, x.q, x.v).ok());
    }
    s.push_back(x);
  }
  return s;
}

/// Every term of the equation of motion from MuJoCo at (q, v), in spwbc's coordinates (v_mj = P v,
/// v̇_mj = P v̇ + Ṗ v; mujoco_state.hpp): H = Pᵀ H_mj P, C + g = Pᵀ (qfrc_bias + H_mj Ṗ v),
/// J_l = −efc_J P (translation rows of a connect, docs/conventions.md), J_sole = [jacr; jacp] P,
/// and J̇_l v by central differences of efc_J along v_mj.
struct MujocoTerms {
  MatX H, Jl, Jsole;
  VecX nle, dJlv;
};
MujocoTerms mujocoTerms(Mujoco& mj, const Vec<NQ>& q, const Vec<NV>& v) {
  MujocoTerms t;
  const int nv = mj.m->nv;
  mj.forward(q, v);
  const MatX P = mj.map.velocityMap(q);
  const VecX Pdv = mj.map.velocityMapDotTimes(q, v);
  MatX Hmj(nv, nv);
  mj_fullM(mj.m, Hmj.data(), mj.d->qM);
  t.H = P.transpose() * Hmj * P;
  const VecX bias = Eigen::Map<const VecX>(mj.d->qfrc_bias, nv);
  t.nle = P.transpose() * (bias + Hmj * Pdv);
  const MatX efc = mj.loopRows();
  t.Jl = -efc * P;
  MatX jacp(3, nv), jacr(3, nv), J6(6, nv);
  mj_jacSite(mj.m, mj.d, jacp.data(), jacr.data(), mj.sole);
  J6 << jacr, jacp;
  t.Jsole = J6 * P;
  // d/dt(efc_J) v_mj by central differences along v_mj (h: truncation h² ~ 1e-10, round-off
  // ε/h ~ 1e-11 on J̇ v of order 1)
  const double h = 1e-5;
  const VecX vmj = Eigen::Map<const VecX>(mj.d->qvel, nv);
  const std::vector<mjtNum> qpos0(mj.d->qpos, mj.d->qpos + mj.m->nq);
  MatX Jpm[2];
  for (int s = 0; s < 2; ++s) {
    std::copy(qpos0.begin(), qpos0.end(), mj.d->qpos);
    mj_integratePos(mj.m, mj.d->qpos, mj.d->qvel, s == 0 ? h : -h);
    mj_forward(mj.m, mj.d);
    Jpm[s] = mj.loopRows();
  }
  std::copy(qpos0.begin(), qpos0.end(), mj.d->qpos);
  mj_forward(mj.m, mj.d);
  t.dJlv = -((Jpm[0] - Jpm[1]) / (2 * h)) * vmj - efc * Pdv;  // d/dt(−efc_J P) v
  return t;
}

/// Generalized force of the controller's solution minus MuJoCo's dynamics:
/// H v̇ + C + g − Sᵀτ − J_lᵀ λ_l − J_soleᵀ W (zero if the solution obeys MuJoCo's equation of
/// motion with the controller's loop forces and contact wrench). J_l = −efc_J P, so the λ_l of the
/// check are the controller's own (same rows, same sign).
template <class Out>
VecX eomResidual(const MujocoTerms& t, const Out& out, bool stance_mode) {
  VecX tau = VecX::Zero(NV);
  for (int i = 0; i < NA; ++i) tau[Tree::actuated_v[std::size_t(i)]] = out.tau_unclamped[i];
  VecX r = t.H * out.vdot + t.nle - tau - t.Jl.transpose() * out.lambda_l;
  if (stance_mode) r -= t.Jsole.transpose() * out.wrench[0];
  return r;
}

TEST_F(FourBarKnee, FdAndRdObeyMujocosDynamicsThroughTheFourBar) {
  static wbc::Wbc<FourBarKneeLeg, wbc::Formulation::FD, Stack> fd(model, lm, params);
  static wbc::Wbc<FourBarKneeLeg, wbc::Formulation::RD, Stack> rd(model, lm, params);
  const auto all = states(model, data, lm);
  WorstError wH("fourbar knee: H vs Pᵀ mj_fullM P"), wN("fourbar knee: C+g vs MuJoCo's"),
      wJ("fourbar knee: J_l vs -efc_J P"), wFd("fourbar knee FD: EoM residual [N, N m]"),
      wRd("fourbar knee RD (parallel v̇ = 0): EoM residual [N, N m]"),
      wAcc("fourbar knee FD: loop acceleration vs MuJoCo [m/s²]"),
      wHold("fourbar knee: RD - FD motor torques at rest [N m]"),
      wRel("fourbar knee: |RD - FD| / |FD| motor torques, moving");
  double rd_loop_acc = 0, knee_acc = 0;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const auto& [q, q_hold, v] = all[k];
    const MujocoTerms t = mujocoTerms(mj, q, v);  // the model itself: the same in every mode
    auto refs = wbc::holdReferences(model, data, params, q_hold);
    for (int mode = 0; mode < 2; ++mode) {  // each mode's HQP sees the states in the same order
      refs.mode = mode;
      wbc::WbcOutput<FourBarKneeLeg> of, orr;
      ASSERT_EQ(fd.tick(q, v, refs, of), wbc::WbcStatus::Ok) << mode << " " << k;
      ASSERT_EQ(rd.tick(q, v, refs, orr), wbc::WbcStatus::Ok) << mode << " " << k;
      if (mode == 0) {  // H, C + g and J_l of the tick (fd.kin holds the last tick's)
        wH.add((t.H - MatX(fd.kin.H)).cwiseAbs().maxCoeff());
        wN.add((t.nle - VecX(fd.kin.nle)).cwiseAbs().maxCoeff());
        wJ.add((t.Jl - MatX(fd.kin.Jl)).cwiseAbs().maxCoeff());
      }
      wFd.add(eomResidual(t, of, mode == 0).cwiseAbs().maxCoeff());
      wRd.add(eomResidual(t, orr, mode == 0).cwiseAbs().maxCoeff());
      wAcc.add((t.Jl * of.vdot + t.dJlv).cwiseAbs().maxCoeff());
      EXPECT_EQ(orr.vdot[kMotor], 0.0);  // RD has no parallel acceleration variables
      rd_loop_acc = std::max(rd_loop_acc, (t.Jl * orr.vdot + t.dJlv).cwiseAbs().maxCoeff());
      knee_acc = std::max(knee_acc, std::abs(of.vdot[kKnee]));
      if (k == 0 && mode == 0) wHold.add((orr.tau_unclamped - of.tau_unclamped).cwiseAbs().maxCoeff());
      else wRel.add((orr.tau_unclamped - of.tau_unclamped).norm() / of.tau_unclamped.norm());
      EXPECT_GT(of.tau_unclamped.cwiseAbs().maxCoeff(), mode == 0 ? 5.0 : 0.1) << mode << " " << k;
    }
  }
  std::printf("[ measured ] largest |v̇_knee| %.2f rad/s²; RD's loop-acceleration error (its neglected "
              "parallel v̇) up to %.3f m/s²\n", knee_acc, rd_loop_acc);
  // Model vs MuJoCo: measured H 4.9e-15, C+g 2.8e-14, J_l 3.3e-16 (round-off); 1e-12 as for the
  // other generated models.
  EXPECT_LT(wH.value(), 1e-12);
  EXPECT_LT(wN.value(), 1e-12);
  EXPECT_LT(wJ.value(), 1e-12);
  // EoM residuals: measured 2.3e-6 (FD and RD alike) on loop forces up to 800 N, worst at the
  // knee's row (zero passive torque, level 1) and the base rows (level 0): the HQP's accuracy
  // (regularised normal equations, docs/qp.md; the reference biped's tests allow 1e-5 at level 0).
  // A unit transmission assumed, or the loop force on the wrong rows, gives residuals of the size
  // of the knee torque (10-50 N m).
  EXPECT_LT(wFd.value(), 2e-5);
  EXPECT_LT(wRd.value(), 2e-5);
  // FD's accelerations close the loop (eq. 6) in MuJoCo's terms: measured 1.3e-6 m/s², the same
  // HQP accuracy (the finite-difference J̇ v is good to ~1e-10).
  EXPECT_LT(wAcc.value(), 1e-5);
  // RD leaves the parallel accelerations out: its v̇ does not close the loop when the knee
  // accelerates (the approximation is visible: measured up to 23 m/s² at the closure point), yet
  // its torques stay within 1.7 % of FD's (the crank and coupler weigh 0.2 of the leg's 13.9 kg).
  // At rest on the hold references both solve nearly the same problem (v̇* ≤ 3e-4: the hold wrench
  // acts at the sole centre, not under the CoM, so level 2 trades it against a small
  // acceleration): measured 4.4e-7 N m.
  EXPECT_GT(rd_loop_acc, 1.0);
  EXPECT_LT(wHold.value(), 5e-6);
  EXPECT_LT(wRel.value(), 0.05);
}

TEST_F(FourBarKnee, DmcMapsTheSerialKneeTorqueThroughTheTransmission) {
  // DMC: the serial WBC's knee torque τ_k becomes the motor torque τ_k / (θ̇_m / θ̇_k) (virtual
  // power through the massless four-bar, τ_k θ̇_k = τ_m θ̇_m), with the ratio from the geometry.
  static wbc::Wbc<FourBarKneeLeg, wbc::Formulation::DMC, Stack> dmc(model, lm, params);
  using ST = wbc::SerialTree<fk::Loops>;
  using STree = wbc::SerialTree_t<fk::Loops>;
  int serial_knee = -1, motor = -1;
  for (int i = 0; i < STree::NV_ACTUATED; ++i)
    if (ST::serial_to_full[std::size_t(STree::bodyOfV(STree::actuated_v[std::size_t(i)]))] == B::shank) serial_knee = i;
  for (int i = 0; i < NA; ++i)
    if (Tree::actuated_v[std::size_t(i)] == kMotor) motor = i;
  ASSERT_GE(serial_knee, 0);
  ASSERT_GE(motor, 0);
  const auto all = states(model, data, lm);
  WorstError w("fourbar knee DMC: τ_m · ratio − τ_k,serial [N m]");
  for (const auto& [q, q_hold, v] : all) {
    const auto refs = wbc::holdReferences(model, data, params, q_hold);
    wbc::WbcOutput<FourBarKneeLeg> out;
    ASSERT_EQ(dmc.tick(q, v, refs, out), wbc::WbcStatus::Ok);
    mj.forward(q, v);
    const double r = analyticTransmission(mj);
    w.add(std::abs(out.tau_unclamped[motor] * r - out.tau_serial[serial_knee]));
    EXPECT_GT(std::abs(out.tau_serial[serial_knee]), 1.0);
  }
  // measured 8e-11 N m on knee torques of ~20 N m (the loops closed to 1e-12 by SPIK): 1e-9
  EXPECT_LT(w.value(), 1e-9);
}

}  // namespace
