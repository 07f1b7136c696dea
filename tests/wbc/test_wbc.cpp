// FD-WBC, RD-WBC and DMC of the reference biped against independent checks: the full equations
// of motion through RNEA (eq. 9), the loop-acceleration constraint through the loop layer (eq. 6),
// contacts (eq. 17), friction and torque bounds (eqs. 15-16), a hand-computed quasi-static stance,
// Table V sizes, the Fig. 7 disturbances on the QP's unclamped torques, and bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "state_record.hpp"
#include "wbc_fixture.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_wbc {

using namespace spwbc;
using namespace spwbc::test;
using namespace spwbc::robots;
using wbc::ContactPhase;

// Table V: n_q (QP variables) and n_c (loop-acceleration rows) per contact phase.
static_assert(BipedFdWbc::Problem<0>::NX == 78 && BipedFdWbc::Problem<1>::NX == 62 && BipedFdWbc::Problem<3>::NX == 46);
static_assert(BipedRdWbc::Problem<0>::NX == 62 && BipedRdWbc::Problem<2>::NX == 46 && BipedRdWbc::Problem<3>::NX == 30);
static_assert(BipedFdWbc::Problem<0>::N_LOOP_ROWS == 12 && BipedRdWbc::Problem<0>::N_LOOP_ROWS == 0);
// RD's acceleration variables are the base and serial DoFs only: parallel v̇ ≡ 0 by the layout of ξ.
static_assert([] {
  for (int k : BipedRdWbc::Problem<0>::Traits::vsel)
    for (int p : BipedTree::parallel_v)
      if (k == p) return false;
  return BipedRdWbc::Problem<0>::NVD == 18 && BipedFdWbc::Problem<0>::NVD == 34;
}());
// DMC: the derived serial model (13 bodies, nv 18, 12 actuated incl. the ankle pitch / roll).
static_assert(BipedDmc::PTree::NB == 13 && BipedDmc::PTree::NV == 18 && BipedDmc::PTree::NV_ACTUATED == 12);
static_assert(BipedDmc::Problem<0>::NX == 18 + 32 && BipedDmc::Problem<3>::NX == 18);

namespace {
template <class Ctrl>
void randomStates(WbcFixture& f, Ctrl& ctrl, const char* name, WorstError (&err)[5], Scalar& min_loop_violation,
                  int& degraded, int& n) {
  for (int k = 0; k < 160 && n < 100; ++k) {
    Vec<39> q;
    Vec<34> v;
    if (!f.randomClosedState(q, v)) continue;
    ++n;
    WbcOutput out;
    for (ContactPhase ph : {ContactPhase::DS, ContactPhase::LS, ContactPhase::RS, ContactPhase::NS}) {
      auto ref = f.standing(q);
      ref.mode = int(ph);
      const auto st = ctrl.tick(q, v, ref, out);
      ASSERT_TRUE(st == wbc::WbcStatus::Ok || st == wbc::WbcStatus::Degraded) << name << " " << qp::to_string(out.qp_status);
      degraded += st == wbc::WbcStatus::Degraded;
      const WbcChecks c = checkSolution<BipedDescription>(f.model, f.data, f.loops, f.ld, f.params, q, v, out, int(ph));
      err[0].add(c.base);
      err[1].add(c.passive);
      err[2].add(c.actuated);
      err[3].add(c.loop_acc);
      err[4].add(c.contact);
      min_loop_violation = std::min(min_loop_violation, c.loop_acc);
      EXPECT_LE(c.torque_excess, 1e-6) << name;  // eq. 16 on the QP's own torques
    }
    const auto& ds = ctrl.template problem<0>();
    for (int i = 0; i < ds.NF; ++i) EXPECT_GE(ds.lambda_c[i], -1e-8) << name;
  }
}
/// The ticks of tests/wbc/data_walk_single_support.txt (the fields of examples::recordFields).
struct WalkTick {
  Vec<39> q;
  Vec<34> v;
  BipedReferences ref;
};
std::vector<WalkTick> walkSingleSupportTicks() {
  std::vector<WalkTick> ticks;
  std::ifstream in(std::string(SPWBC_SOURCE_DIR) + "/tests/wbc/data_walk_single_support.txt");
  std::string line;
  std::getline(in, line);  // comment
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    WalkTick t;
    double mode = 0;
    examples::recordFields(mode, t.q, t.v, t.ref, [&](double* p, int k) {
      for (int i = 0; i < k; ++i) ls >> p[i];
    });
    if (ls.fail()) return {};
    t.ref.mode = int(mode);
    ticks.push_back(t);
  }
  return ticks;
}
}  // namespace

TEST(Wbc, FdSatisfiesTheFullEquationsOfMotionAndLoopConstraints) {
  static WbcFixture f;
  static BipedFdWbc fd(f.model, f.loops, f.params);
  WorstError err[5] = {WorstError("FD base rows of eq. 9 [N, N m]"), WorstError("FD passive rows (eq. 14) [N m]"),
                       WorstError("FD actuated rows vs tau (eq. 16)"), WorstError("FD loop acceleration J_l v̇ - γ (eq. 6)"),
                       WorstError("FD contact acceleration (eq. 17)")};
  int degraded = 0, n = 0;
  Scalar min_loop = 1e9;
  randomStates(f, fd, "FD", err, min_loop, degraded, n);
  EXPECT_GE(n, 80);
  std::printf("[ status   ] FD: %d of %d ticks degraded (a lower level failed)\n", degraded, 4 * n);
  // Every level of these problems is feasible by construction (levels >= 1 keep the point of the
  // level above): a Degraded tick is a solver failure (measured 0 of 400, Release and ASan -O1).
  EXPECT_EQ(degraded, 0);
  // Level-0 rows hold to the HQP's regularisation bias (eps = 1e-8 on steps of ~1e3 N): tolerances
  // in N, N m and m/s² (measured: base 1.8e-7, loop 1.1e-5, contacts 1.1e-5).
  EXPECT_LT(err[0].value(), 1e-5);
  EXPECT_LT(err[1].value(), 0.05);  // level 1, shared with the body task; relative 1e-4 of the torques
  EXPECT_LT(err[2].value(), 1e-6);
  EXPECT_LT(err[3].value(), 1e-4);
  EXPECT_LT(err[4].value(), 1e-4);
}

TEST(Wbc, RdDropsEq6AndSatisfiesTheRest) {
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops, f.params);
  WorstError err[5] = {WorstError("RD base rows of eq. 9"), WorstError("RD passive rows (eq. 14, soft, level 1)"),
                       WorstError("RD actuated rows vs tau"), WorstError("RD loop acceleration violation (eq. 6 dropped)"),
                       WorstError("RD contacts (eq. 17)")};
  int degraded = 0, n = 0;
  Scalar min_loop = 1e9;
  randomStates(f, rd, "RD", err, min_loop, degraded, n);
  EXPECT_GE(n, 80);
  std::printf("[ status   ] RD: %d of %d ticks degraded; smallest eq. 6 residual %.3g\n", degraded, 4 * n, min_loop);
  EXPECT_EQ(degraded, 0);  // feasible by construction, as FD's (measured 0 of 400)
  EXPECT_LT(err[0].value(), 1e-5);
  EXPECT_LT(err[2].value(), 1e-6);
  EXPECT_LT(err[4].value(), 1e-4);
  EXPECT_LT(err[1].value(), 2.0);  // the neglected parallel inertia shows up here (Sec. III-B)
  // RD does not enforce eq. 6: with parallel v̇ = 0 and moving cranks the loop accelerations are
  // violated on every random state (J_l v̇ − γ = −γ at the parallel columns' zero accelerations).
  EXPECT_GT(min_loop, 1e-3);
}

TEST(Wbc, RdKeepsEq14OnlyWhereTheLoopForcesReach) {
  // The rows of eq. 14 RD keeps at the parallel DoFs span range(J_{l,P}ᵀ) (wbc/loop_reachable_rows.hpp).
  // Independent check: J_l from the loop layer, its null space at the parallel passive columns from
  // an SVD, and the analytic one: each rod's closure point lies on the rod's axis (its -z), so the
  // rod spinning about it (the rod joint's z DoF) is the only motion the closures do not see.
  static WbcFixture f;
  constexpr auto pp = BipedTree::passive_parallel_v;
  static_assert(pp.size() == 12);
  int checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Vec<39> q;
    Vec<34> v;
    if (!f.randomClosedState(q, v)) continue;
    computeJointJacobians(f.model, f.data, q);
    computeLoopJacobian(f.model, f.data, f.loops, f.ld);
    Mat<12, 12> B;
    const int r = wbc::detail::loopReachableBasis(f.ld.J.data(), 12, pp.data(), 12, B.data());
    Eigen::MatrixXd Jp(12, 12);
    for (int k = 0; k < 12; ++k) Jp.col(k) = f.ld.J.col(pp[std::size_t(k)]);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jp, Eigen::ComputeFullV);
    const Eigen::VectorXd sv = svd.singularValues();
    const int rank = int((sv.array() > 1e-9 * sv[0]).count());
    EXPECT_EQ(r, rank);
    EXPECT_EQ(r, 8);  // 2 ankles x 2 rods x (3 ball DoFs - the spin)
    const Eigen::MatrixXd Br = B.topRows(r);
    EXPECT_LT((Br * Br.transpose() - Eigen::MatrixXd::Identity(r, r)).norm(), 1e-12);
    EXPECT_LT((Br * svd.matrixV().rightCols(12 - rank)).norm(), 1e-12);  // no row along the null space
    EXPECT_EQ(B.bottomRows(12 - r).norm(), 0.0);
    for (int k = 0; k < 12; ++k) {  // the analytic null space: the rods' z DoFs
      const int dof = pp[std::size_t(k)];
      const bool spin = dof == BipedTree::idx_v[std::size_t(BipedBodies::rod_a[0])] + 2 ||
                        dof == BipedTree::idx_v[std::size_t(BipedBodies::rod_b[0])] + 2 ||
                        dof == BipedTree::idx_v[std::size_t(BipedBodies::rod_a[1])] + 2 ||
                        dof == BipedTree::idx_v[std::size_t(BipedBodies::rod_b[1])] + 2;
      EXPECT_EQ(Jp.col(k).norm() < 1e-12, spin) << "DoF " << dof << ": |J_l column| " << Jp.col(k).norm();
      if (spin) {
        EXPECT_LT(Br.col(k).norm(), 1e-15);
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(Wbc, RdSwingLegTracksAsWellAsFd) {
  // Single support while walking: RD's swing-sole task (level 2) is met as well as FD's. Were RD to
  // keep eq. 14 along the rods' spin (no loop force there), those rows would take DoFs of the swing
  // leg at level 1 and the swing sole would miss its acceleration (measured on the first swing of a
  // walk with RD keeping every row: RD 27-34 m/s² against FD 0.03-0.3 in the sole's angular rows).
  // Ticks: the first swing of a MuJoCo walk (tests/wbc/data_walk_single_support.txt, ten ticks of a
  // biped_sim --record, the fields of examples::recordFields in text). The residual
  // J v̇* + J̇v − a* of the swing sole is computed here from the dynamics layer, not from the rows.
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops, f.params);
  static BipedFdWbc fd(f.model, f.loops, f.params);
  const auto ticks = walkSingleSupportTicks();
  ASSERT_EQ(ticks.size(), 10u);
  const auto& gains = rd.task<wbc::OpenContactTracking>().gains;
  const int swing = BipedFrames::sole[1], foot = BipedBodies::foot[1];
  const SE3& X = f.params.frame_placement[std::size_t(swing)];
  WorstError e_rd("RD swing-sole residual (walking, LS) [m/s², rad/s²]"), e_fd("FD swing-sole residual (walking, LS)");
  int n = 0;
  for (const WalkTick& t : ticks) {
    const Vec<39>& q = t.q;
    const Vec<34>& v = t.v;
    const BipedReferences& ref = t.ref;
    ASSERT_EQ(ref.mode, int(ContactPhase::LS));
    WbcOutput o_rd, o_fd;
    ASSERT_EQ(rd.tick(q, v, ref, o_rd), wbc::WbcStatus::Ok);
    ASSERT_EQ(fd.tick(q, v, ref, o_fd), wbc::WbcStatus::Ok);
    Mat<6, 34> J;
    computeJointJacobians(f.model, f.data, q);
    getFrameJacobian(f.model, f.data, foot, X, ReferenceFrame::LocalWorldAligned, J);
    computeBiasAccelerations(f.model, f.data, q, v);
    const Motion bias = frameBiasAcceleration(f.model, f.data, foot, X, ReferenceFrame::LocalWorldAligned);
    forwardKinematics(f.model, f.data, q);
    const Motion target = wbc::pdAcceleration(f.data.oMi[std::size_t(foot)] * X, J * v, ref.frame[std::size_t(swing)], gains);
    const Scalar r_rd = (J * o_rd.vdot + bias - target).norm(), r_fd = (J * o_fd.vdot + bias - target).norm();
    e_rd.add(r_rd);
    e_fd.add(r_fd);
    // measured: RD within 2 % of FD on every tick (0.013-13 m/s²: the parallel inertia RD neglects);
    // the lost swing DoFs cost 27 m/s²
    EXPECT_LE(r_rd, 1.1 * r_fd + 0.01) << "tick " << n;
    ++n;
  }
  EXPECT_EQ(n, 10);
}

TEST(Wbc, HotStartAgreesWithTheActiveSetQpOnConsecutiveTicks) {
  // The HQP's hot start (HqpSettings::hot_start, qp/working_set_lsq.hpp) against the active-set
  // warm start on the same consecutive ticks: the recorded first swing of a walk
  // (data_walk_single_support.txt), each tick followed by 9 ticks whose joint speeds drift by
  // 1e-3 rad/s per tick, as between control ticks. Asserted on the QP's unclamped torques and on
  // every level's task residual ||A_i xi - b_i||, the quantities the hierarchy fixes.
  static WbcFixture f;
  static BipedRdWbc rd_hot(f.model, f.loops, f.params), rd_as(f.model, f.loops, f.params);
  static BipedFdWbc fd_hot(f.model, f.loops, f.params), fd_as(f.model, f.loops, f.params);
  rd_as.forEachProblem([](auto& p) { p.hqp.settings.hot_start = false; });
  fd_as.forEachProblem([](auto& p) { p.hqp.settings.hot_start = false; });
  WorstError tau_rd("RD hot vs active-set start: |tau| [N m]"), tau_fd("FD hot vs active-set start: |tau| [N m]");
  WorstError task("hot vs active-set start: level task residual (relative)");
  long hot = 0, levels = 0;
  auto compare = [&](auto& a, auto& b, const Vec<39>& q, const Vec<34>& v, const BipedReferences& ref, WorstError& e) {
    WbcOutput oa, ob;
    ASSERT_EQ(a.tick(q, v, ref, oa), wbc::WbcStatus::Ok);
    ASSERT_EQ(b.tick(q, v, ref, ob), wbc::WbcStatus::Ok);
    e.add((oa.tau_unclamped - ob.tau_unclamped).lpNorm<Eigen::Infinity>());
    const auto& ha = a.template problem<1>().hqp;
    const auto& hb = b.template problem<1>().hqp;
    hot += ha.hotLevels();
    levels += ha.kNumLevels;
    EXPECT_EQ(hb.hotLevels(), 0);
    staticFor<std::decay_t<decltype(ha)>::kNumLevels>([&](auto L) {
      const auto& la = ha.template level<decltype(L)::value>();
      const auto& lb = hb.template level<decltype(L)::value>();
      const Scalar ra = (la.A * ha.solution() - la.b).norm(), rb = (lb.A * hb.solution() - lb.b).norm();
      task.add(std::fabs(ra - rb) / std::max<Scalar>(1.0, rb));
    });
  };
  for (const WalkTick& t : walkSingleSupportTicks()) {
    for (int step = 0; step < 10; ++step) {
      Vec<34> vk = t.v;
      vk.tail(28).array() += 1e-3 * step;
      compare(rd_hot, rd_as, t.q, vk, t.ref, tau_rd);
      compare(fd_hot, fd_as, t.q, vk, t.ref, tau_fd);
    }
  }
  EXPECT_EQ(levels, 10L * 10 * 2 * 3);
  // measured (Release): RD 4.7e-9, FD 7.0e-9 N m; task residuals 5.0e-10 relative; 574 of 600
  // levels hot; bounds ~10x
  EXPECT_LT(tau_rd.value(), 5e-8);
  EXPECT_LT(tau_fd.value(), 7e-8);
  EXPECT_LT(task.value(), 5e-9);
  EXPECT_GT(hot, levels / 2);  // most levels are solved by the hot start
  std::printf("[ info     ] hot start solved %ld of %ld levels\n", hot, levels);
}

TEST(Wbc, QuasiStaticStandingMatchesHandComputation) {
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops, f.params);
  static BipedFdWbc fd(f.model, f.loops, f.params);
  static BipedDmc dmc(f.model, f.loops, f.params);
  ASSERT_TRUE(dmc.ok());
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  const Vec<34> v = Vec<34>::Zero();
  const auto ref = f.standing(q);
  const Scalar mg = f.model.totalMass() * 9.81;
  const Vector3 com = centerOfMass(f.model, f.data, q);
  // Hand statics of the leg in the sagittal plane: for the subtree below a pitch joint at world x_j,
  // τ = (x_cop − x_j) f_z − Σ m_i g (x_i − x_j) (x_i: CoM of body i), with x_cop = x_com (moment
  // balance of the whole robot standing still, both feet alike). Loop forces are internal to the
  // subtree below the knee.
  const auto jointTorque = [&](int joint, std::initializer_list<int> bodies) {
    const Scalar xj = f.data.oMi[std::size_t(joint)].p.x();
    Scalar s = (com.x() - xj) * 0.5 * mg;
    for (int b : bodies)
      s -= f.model.inertia[std::size_t(b)].m * 9.81 * (f.data.oMi[std::size_t(b)].actPoint(f.model.inertia[std::size_t(b)].com()).x() - xj);
    return s;
  };
  const Scalar knee_hand = jointTorque(4, {4, 5, 6, 7, 8, 9, 10});
  const Scalar hip_hand = jointTorque(3, {3, 4, 5, 6, 7, 8, 9, 10});
  for (int c = 0; c < 3; ++c) {
    WbcOutput out;
    const auto st = c == 0 ? rd.tick(q, v, ref, out) : (c == 1 ? fd.tick(q, v, ref, out) : dmc.tick(q, v, ref, out));
    ASSERT_EQ(st, wbc::WbcStatus::Ok);
    std::printf("[ stance   ] %s: fz %.3f / %.3f N (mg/2 = %.3f), knee %.4f (hand %.4f), hip pitch %.4f (hand %.4f), "
                "motors %.4f %.4f N m\n", c == 0 ? "RD" : (c == 1 ? "FD" : "DMC"), out.wrench[0][5], out.wrench[1][5],
                0.5 * mg, out.tau_unclamped[3], knee_hand, out.tau_unclamped[2], hip_hand, out.tau_unclamped[4], out.tau_unclamped[5]);
    // Tolerances: the HQP's regularisation (eps = 1e-8) biases level-0 rows by ~1e-3 N here.
    EXPECT_NEAR(out.wrench[0][5] + out.wrench[1][5], mg, 1e-2);
    EXPECT_NEAR(out.wrench[0][5], out.wrench[1][5], 1e-2);
    for (int s = 0; s < 2; ++s) {
      EXPECT_NEAR(out.wrench[std::size_t(s)][3], 0.0, 1e-2);
      EXPECT_NEAR(out.wrench[std::size_t(s)][4], 0.0, 1e-2);
    }
    // left and right legs mirror each other (hip yaw/roll flip sign with y; pitch and knee equal)
    EXPECT_NEAR(out.tau_unclamped[3], out.tau_unclamped[9], 2e-2);
    EXPECT_NEAR(out.tau_unclamped[2], out.tau_unclamped[8], 2e-2);
    EXPECT_NEAR(out.tau_unclamped[3], knee_hand, 2e-2);  // 0.1 % of the knee torque
    EXPECT_NEAR(out.tau_unclamped[2], hip_hand, 2e-2);
    EXPECT_NEAR(out.vdot.norm(), 0.0, 1e-2);
  }
}

TEST(Wbc, DisturbancesKeepTheQpTorquesWithinLimitsUnlikeDmc) {
  // The Fig. 7 setting as an instantaneous state: right after a ball hits the pelvis, the pelvis
  // moves at 1.5-3.5 m/s, the references hold the stance; the PD law of eq. 18 asks for a large
  // correction. Asserted on the unclamped torques of the solutions (Π_a e(ξ*) for RD / FD, the
  // mapped motor torques for DMC), not on the clamped output.
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops, f.params);
  static BipedFdWbc fd(f.model, f.loops, f.params);
  static BipedDmc dmc(f.model, f.loops, f.params);
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  const Vec<12> lim = f.model.effortLimit(BipedTree::actuated_v);
  bool dmc_exceeded = false;
  const char* names[3] = {"sagittal", "coronal", "diagonal"};
  for (Scalar speed : {1.5, 2.5, 3.5}) {
    for (int dir = 0; dir < 3; ++dir) {
      Vec<34> v = Vec<34>::Zero();  // the whole robot moves with the pelvis
      if (dir != 1) { v[3] = speed; v[1] = speed / 1.5; }          // forward, pitching
      if (dir != 0) { v[4] = speed; v[0] = -speed; }               // sideways, rolling
      auto ref = f.standing(q);
      ref.wrench[0].setZero();
      ref.wrench[1].setZero();
      WbcOutput o_rd, o_fd, o_dmc;
      ASSERT_EQ(rd.tick(q, v, ref, o_rd), wbc::WbcStatus::Ok);
      ASSERT_EQ(fd.tick(q, v, ref, o_fd), wbc::WbcStatus::Ok);
      ASSERT_EQ(dmc.tick(q, v, ref, o_dmc), wbc::WbcStatus::Ok);
      // the tick's torques are the QP's (eq. 16): tau_unclamped = Π_a e(ξ*) of the mode problem
      EXPECT_EQ((o_rd.tau_unclamped - rd.problem<0>().tau).norm(), 0.0);
      const Scalar m_rd = (o_rd.tau_unclamped.cwiseAbs() - lim).maxCoeff(),
                   m_fd = (o_fd.tau_unclamped.cwiseAbs() - lim).maxCoeff(),
                   m_dmc = (o_dmc.tau_unclamped.cwiseAbs() - lim).maxCoeff();
      std::printf("[ disturb  ] %s %.1f m/s: max(|tau| - limit): RD %.2f, FD %.2f, DMC %.2f N m; DMC ankle motors "
                  "%.1f %.1f %.1f %.1f\n", names[dir], speed, m_rd, m_fd, m_dmc, o_dmc.tau_unclamped[4],
                  o_dmc.tau_unclamped[5], o_dmc.tau_unclamped[10], o_dmc.tau_unclamped[11]);
      EXPECT_LE(m_rd, 1e-6);
      EXPECT_LE(m_fd, 1e-6);
      EXPECT_EQ(o_dmc.limit_exceeded, m_dmc > 1e-9);
      EXPECT_LE((o_dmc.tau.cwiseAbs() - lim).maxCoeff(), 0.0);  // what goes to the drives is clamped
      dmc_exceeded = dmc_exceeded || m_dmc > 1e-6;
    }
  }
  EXPECT_TRUE(dmc_exceeded) << "DMC should exceed a motor limit in at least one disturbance";
}

TEST(Wbc, BadInputGivesAStatusAndFallbackNeverNaN) {
  static WbcFixture f;
  static BipedRdWbc rd(f.model, f.loops, f.params);
  Vec<39> q;
  ASSERT_TRUE(bipedCrouchedConfiguration(f.model, f.loops, q));
  Vec<34> v = Vec<34>::Zero();
  auto ref = f.standing(q);
  WbcOutput out;
  ASSERT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::Ok);
  const Vec<12> good = out.tau;
  v[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::NonFiniteInput);
  EXPECT_TRUE(out.fallback);
  EXPECT_TRUE(out.tau.allFinite());
  EXPECT_LT((out.tau - good).norm(), 1e-12);  // held
  for (int k = 0; k < rd.settings.fallback_hold_ticks + 1; ++k) rd.tick(q, v, ref, out);
  EXPECT_EQ(out.tau.norm(), 0.0);  // then zero: the drives' damping takes over
  v[7] = 0;
  ref.frame[BipedFrames::pelvis].p[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::NonFiniteInput);
  ref.frame[BipedFrames::pelvis].p[0] = q[0];
  ref.frame[BipedFrames::pelvis].R(0, 0) = 2.0;  // not a rotation
  EXPECT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::InvalidInput);
  ref.frame[BipedFrames::pelvis].R.setIdentity();
  Vec<39> qz = q;
  qz.segment<4>(3).setZero();  // zero base quaternion
  EXPECT_EQ(rd.tick(qz, v, ref, out), wbc::WbcStatus::InvalidInput);
  ref.mode = 4;
  EXPECT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::InvalidMode);
  EXPECT_TRUE(out.tau.allFinite());
  ref.mode = 0;
  EXPECT_EQ(rd.tick(q, v, ref, out), wbc::WbcStatus::Ok);
  EXPECT_FALSE(out.fallback);
}
}  // namespace test_wbc
