// spwbc_codegen's generated headers (built by spwbc_generate_model from the MJCF files beside this
// test, and from models/biped.xml):
//   - round trip: the header generated from models/biped.xml is the hand-written reference biped
//     (same Tree and LoopSet types; H, C+g, J_l, γ and SPIK equal to ≤ 1e-12 on closed
//     configurations);
//   - every other test model against MuJoCo 2.2.2 loading the same file (mj_fullM, qfrc_bias,
//     efc_J / efc_pos of the <connect>/<weld> rows) on random closed configurations (closed by our
//     forward solver, the closure then confirmed by MuJoCo's efc_pos).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "ankle.hpp"
#include "ankle_tilted.hpp"
#include "ankle_rotated_motors.hpp"
#include "mujoco_backend.hpp"
#include "mujoco_state.hpp"
#include "ball_weld.hpp"
#include "fourbar.hpp"
#include "fourbar_reversed.hpp"
#include "fourbar_urdf.hpp"
#include "gen_biped.hpp"
#include "knee_leg.hpp"
#include "spwbc/algorithms/crba.hpp"
#include "spwbc/algorithms/rnea.hpp"
#include "spwbc/robots/biped_loops.hpp"
#include "random_state.hpp"
#include "test_utils.hpp"

namespace {

using namespace spwbc;
using spwbc::test::WorstError;
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Worst |difference| of H, C+g, J_l (and φ) and γ between two models of the same mechanism with
/// the same q / v layout (each a Model, LoopModel, Data, LoopData tuple), at (q, v).
struct PairErrors {
  double M = 0, nle = 0, J = 0, gamma = 0;
};
template <class MA, class LA, class DA, class LDA, class MB, class LB, class DB, class LDB, class Q, class V>
PairErrors compareModels(const MA& ma, const LA& la, DA& da, LDA& lda, const MB& mb, const LB& lb, DB& db, LDB& ldb,
                         const Q& q, const V& v) {
  PairErrors e;
  crba(ma, da, q);
  crba(mb, db, q);
  e.M = (da.M - db.M).cwiseAbs().maxCoeff();
  nonLinearEffects(ma, da, q, v);
  nonLinearEffects(mb, db, q, v);
  e.nle = (da.nle - db.nle).cwiseAbs().maxCoeff();
  computeJointJacobians(ma, da, q);
  computeJointJacobians(mb, db, q);
  computeLoopJacobian(ma, da, la, lda);
  computeLoopJacobian(mb, db, lb, ldb);
  e.J = std::max((lda.J - ldb.J).cwiseAbs().maxCoeff(), (lda.phi - ldb.phi).cwiseAbs().maxCoeff());
  computeBiasAccelerations(ma, da, q, v);
  computeBiasAccelerations(mb, db, q, v);
  computeLoopBias(ma, da, la, lda);
  computeLoopBias(mb, db, lb, ldb);
  e.gamma = (lda.gamma - ldb.gamma).cwiseAbs().maxCoeff();
  return e;
}

// ------------------------------------------------------------------------------------------------
// Round trip: models/biped.xml -> header == robots/biped.hpp + robots/biped_loops.hpp

static_assert(std::is_same_v<gen_biped::Tree, robots::BipedTree>, "generated tree = hand-written tree");
static_assert(std::is_same_v<gen_biped::Loops, robots::BipedLoops>, "generated loop set = hand-written loop set");

TEST(CodegenRoundTrip, BipedModelParametersEqualReference) {
  const auto ref = robots::makeBipedModel();
  const auto gen = gen_biped::makeModel();
  WorstError w("biped placements/inertias/axes gen vs ref");
  for (int i = 0; i < robots::BipedTree::NB; ++i) {
    const std::size_t k = std::size_t(i);
    EXPECT_STREQ(gen.names[k], ref.names[k]);
    w.add((gen.jointPlacement[k].R - ref.jointPlacement[k].R).cwiseAbs().maxCoeff());
    w.add((gen.jointPlacement[k].p - ref.jointPlacement[k].p).cwiseAbs().maxCoeff());
    if (robots::BipedTree::kinds[k] == JointKind::Revolute) w.add((gen.axis[k] - ref.axis[k]).cwiseAbs().maxCoeff());
    w.add(std::abs(gen.inertia[k].m - ref.inertia[k].m));
    w.add((gen.inertia[k].h - ref.inertia[k].h).cwiseAbs().maxCoeff());
    w.add((gen.inertia[k].I - ref.inertia[k].I).cwiseAbs().maxCoeff());
  }
  // Measured 2e-17 (MuJoCo re-diagonalises the inertias and the MJCF prints 17 digits).
  EXPECT_LT(w.value(), 1e-15);
  for (int k : robots::BipedTree::actuated_v) EXPECT_EQ(gen.effortLimit[k], ref.effortLimit[k]) << k;
  for (int b = 0; b < robots::BipedTree::NB; ++b)
    if (robots::BipedTree::kinds[std::size_t(b)] == JointKind::Revolute) {
      const int iq = robots::BipedTree::idx_q[std::size_t(b)];
      EXPECT_NEAR(gen.lowerPositionLimit[iq], ref.lowerPositionLimit[iq], 1e-15) << ref.names[std::size_t(b)];
      EXPECT_NEAR(gen.upperPositionLimit[iq], ref.upperPositionLimit[iq], 1e-15) << ref.names[std::size_t(b)];
    }
  // Contact polygons from the sole spheres l_foot_k / r_foot_k = bipedGeometry().foot_vertices.
  const auto polys = gen_biped::makeContactPolygons();
  const auto geo = robots::bipedGeometry();
  ASSERT_EQ(gen_biped::Contacts::NP, 2);
  for (int s = 0; s < 2; ++s) {
    const auto& P = polys[std::size_t(s == 0 ? gen_biped::Contacts::l_foot : gen_biped::Contacts::r_foot)];
    EXPECT_EQ(P.body, robots::BipedBodies::foot[s]);
    ASSERT_EQ(P.n, 4);
    for (int v = 0; v < 4; ++v) EXPECT_LT((P.vertices[std::size_t(v)] - geo.foot_vertices[v]).norm(), 1e-15);
  }
}

TEST(CodegenRoundTrip, BipedDynamicsLoopsAndSpikEqualReference) {
  using robots::BipedAnkleIndex;
  const auto ref = robots::makeBipedModel();
  const auto gen = gen_biped::makeModel();
  const auto lref = robots::makeBipedLoopModel(ref);
  const auto lgen = gen_biped::makeLoopModel(gen);
  EXPECT_EQ(lgen.rank_forward, lref.rank_forward);
  EXPECT_EQ(lgen.rank_inverse, lref.rank_inverse);
  static robots::BipedData dr, dg;
  robots::BipedLoopData lr, lg;
  std::mt19937 rng(spwbc::test::kSeed);
  std::uniform_real_distribution<Scalar> u01(0, 1);
  WorstError wM("biped H gen vs ref"), wC("biped C+g gen vs ref"), wJ("biped J_l gen vs ref"),
      wG("biped gamma gen vs ref"), wQ("biped SPIK q gen vs ref");
  int closed = 0;
  for (int n = 0; n < 200; ++n) {
    Vec<39> q;
    randomConfiguration(ref, rng, q);
    // Close the loops: SPIK (reference) to random pitch/roll targets inside the limits.
    Scalar pitch[2], roll[2];
    for (int s = 0; s < 2; ++s) {
      const int ip = BipedAnkleIndex::q_pitch(s), ir = BipedAnkleIndex::q_roll(s);
      pitch[s] = 0.8 * (ref.lowerPositionLimit[ip] + (ref.upperPositionLimit[ip] - ref.lowerPositionLimit[ip]) * u01(rng));
      roll[s] = 0.8 * (ref.lowerPositionLimit[ir] + (ref.upperPositionLimit[ir] - ref.lowerPositionLimit[ir]) * u01(rng));
    }
    Vec<39> q0 = robots::bipedStandingConfiguration();
    q0.head<7>() = q.head<7>();
    for (int b : {1, 2, 3, 4, 11, 12, 13, 14}) {  // hips and knees random, ankles solved
      const int iq = robots::BipedTree::idx_q[std::size_t(b)];
      q0[iq] = q[iq];
    }
    Vec<39> qr = q0, qg = q0;
    const auto rr = robots::solveBipedAnkleIK(ref, dr, lref, lr, qr, pitch, roll);
    for (int s = 0; s < 2; ++s) {
      qg[BipedAnkleIndex::q_pitch(s)] = pitch[s];
      qg[BipedAnkleIndex::q_roll(s)] = roll[s];
    }
    const auto rg = solveInversePosition(gen, dg, lgen, lg, qg);
    ASSERT_EQ(rr.status, rg.status) << n;
    if (!rr.ok()) continue;
    ++closed;
    wQ.add((qr - qg).cwiseAbs().maxCoeff());
    const Vec<34> v = spwbc::test::randomVector<34>(rng);
    const PairErrors e = compareModels(ref, lref, dr, lr, gen, lgen, dg, lg, qr, v);
    wM.add(e.M);
    wC.add(e.nle);
    wJ.add(e.J);
    wG.add(e.gamma);
  }
  EXPECT_GT(closed, 150);
  // The two models differ by MuJoCo's inertia round trip (≤ 1e-17): measured ≤ 1e-14.
  EXPECT_LT(wM.value(), 1e-12);
  EXPECT_LT(wC.value(), 1e-12);
  EXPECT_LT(wJ.value(), 1e-12);
  EXPECT_LT(wG.value(), 1e-12);
  EXPECT_LT(wQ.value(), 1e-12);
}

// ------------------------------------------------------------------------------------------------
// Test models against MuJoCo. q/v conversion: the MuJoCo backend's MujocoStateMap, initialised
// from the generated MujocoIndex; the comparisons below read H and C + g through the generated dof
// permutation (fixed-base models: qvel is a permutation of v).

struct Measured {
  double M = 0, bias = 0, J = 0, phi = 0, closure = 0;
};

template <class Tree, class Loops, class MI, class Gen>
void checkAgainstMujoco(const char* file, const Gen& gen, int samples, Scalar spread, Measured& out) {
  constexpr int NQ = Tree::NQ, NV = Tree::NV, NC = Loops::NC;
  const std::string path = std::string(SPWBC_SOURCE_DIR) + "/tests/codegen/" + file;
  char err[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  ASSERT_NE(m, nullptr) << err;
  m->opt.jacobian = mjJAC_DENSE;
  m->opt.disableflags |= mjDSBL_CONTACT;
  mjData* d = mj_makeData(m);
  ASSERT_EQ(m->nq, NQ);
  ASSERT_EQ(m->nv, NV);
  static_assert(!MI::has_free_flyer, "the MuJoCo cross-checks here use fixed-base models");
  sim::MujocoStateMap<Tree> map;
  std::string map_error;
  ASSERT_TRUE(map.template initFromIndex<MI>(m, &map_error)) << map_error;
  const auto model = gen.makeModel();
  const auto lm = gen.makeLoopModel(model);
  static Data<Tree> data;
  LoopData<Loops> ld;
  std::mt19937 rng(spwbc::test::kSeed);
  std::uniform_real_distribution<Scalar> u(-spread, spread);
  WorstError wM(std::string(file) + ": H vs mj_fullM"), wB(std::string(file) + ": C+g vs qfrc_bias"),
      wJ(std::string(file) + ": J_l vs efc_J (sign/rotation per docs)"), wP(std::string(file) + ": phi vs -efc_pos"),
      wClose(std::string(file) + ": MuJoCo |efc_pos| at our closed q");
  int closed = 0;
  std::vector<double> Mmj(std::size_t(NV * NV));
  for (int n = 0; n < samples; ++n) {
    // A closed configuration: actuated joints moved from the assembly, passive ones solved.
    Vec<NQ> q = gen.referenceConfiguration();
    for (int k : Tree::actuated_v) {
      const int iq = Tree::idx_q[std::size_t(Tree::bodyOfV(k))];
      q[iq] = std::clamp(q[iq] + u(rng), model.lowerPositionLimit[iq], model.upperPositionLimit[iq]);
    }
    const bool close = n % 2 == 0;  // odd samples: loops open (J_l, φ hold everywhere for connects)
    if (!close) {
      Vec<NV> dq = spwbc::test::randomVector<NV>(rng, spread);
      integrate(model, Vec<NQ>(q), dq, q);
    } else {
      const LoopSolverResult r = solveForwardPosition(model, data, lm, ld, q);
      if (!r.ok()) continue;
      ++closed;
    }
    const Vec<NV> v = spwbc::test::randomVector<NV>(rng);
    map.toMujoco(q, v, d);
    mj_forward(m, d);
    mj_fullM(m, Mmj.data(), d->qM);
    crba(model, data, q);
    nonLinearEffects(model, data, q, v);
    double eM = 0, eB = 0;
    for (int i = 0; i < NV; ++i) {
      eB = std::max(eB, std::abs(data.nle[i] - d->qfrc_bias[MI::dof[std::size_t(i)]]));
      for (int j = 0; j < NV; ++j)
        eM = std::max(eM, std::abs(data.M(i, j) - Mmj[std::size_t(MI::dof[std::size_t(i)] * NV + MI::dof[std::size_t(j)])]));
    }
    wM.add(eM);
    wB.add(eB);
    computeJointJacobians(model, data, q);
    computeLoopJacobian(model, data, lm, ld);
    // Equality rows of loop l: consecutive, [translation 3 (; rotation 3 for a weld)].
    int rows = 0;
    for (int l = 0; l < Loops::NL; ++l) {
      int r0 = -1;
      for (int r = 0; r < d->nefc; ++r)
        if (d->efc_type[r] == mjCNSTR_EQUALITY && d->efc_id[r] == MI::equality[std::size_t(l)]) {
          r0 = r;
          break;
        }
      ASSERT_GE(r0, 0);
      auto efcRow = [&](int r) {
        Eigen::Matrix<double, 1, NV> row;
        for (int k = 0; k < NV; ++k) row[k] = d->efc_J[std::size_t(r) * std::size_t(NV) + std::size_t(MI::dof[std::size_t(k)])];
        return row;
      };
      const int our = Loops::row[std::size_t(l)];
      const bool weld = Loops::kinds[std::size_t(l)] == ClosureKind::Weld;
      const int ourTrans = our + (weld ? 3 : 0);
      // Translation rows: MuJoCo p(body1) - p(body2), ours p_succ - p_pred: J_l = -efc_J.
      for (int k = 0; k < 3; ++k) {
        wJ.add((ld.J.row(ourTrans + k) + efcRow(r0 + k)).cwiseAbs().maxCoeff());
        wP.add(std::abs(ld.phi[ourTrans + k] + d->efc_pos[r0 + k]));
        if (close) wClose.add(std::abs(d->efc_pos[r0 + k]));
      }
      rows += 3;
      if (weld && close) {
        // Rotation rows at a closed q: MuJoCo 0.5 R_2ᵀ(ω_1 - ω_2), ours ω_succ - ω_pred (world).
        const Matrix3 R2 = data.oMi[std::size_t(Loops::succs[std::size_t(l)])].R;
        Eigen::Matrix<double, 3, NV> rot;
        for (int k = 0; k < 3; ++k) rot.row(k) = efcRow(r0 + 3 + k);
        wJ.add((ld.J.template middleRows<3>(our) + 2.0 * R2 * rot).cwiseAbs().maxCoeff());
        for (int k = 0; k < 3; ++k) wClose.add(std::abs(d->efc_pos[r0 + 3 + k]));
      }
      if (weld) rows += 3;
    }
    EXPECT_EQ(rows, NC);
  }
  EXPECT_GE(closed, samples / 4) << "forward solves that closed the loops";
  out = {wM.value(), wB.value(), wJ.value(), wP.value(), wClose.value()};
  mj_deleteData(d);
  mj_deleteModel(m);
}

// Adapters: the generated free functions of one namespace.
#define SPWBC_GEN_ADAPTER(ns)                                              \
  struct ns##_gen {                                                        \
    static ns::Model makeModel() { return ns::makeModel(); }               \
    static ns::LoopModel makeLoopModel(const ns::Model& m) { return ns::makeLoopModel(m); } \
    static Vec<ns::Tree::NQ> referenceConfiguration() { return ns::referenceConfiguration(); } \
  };
SPWBC_GEN_ADAPTER(fourbar)
SPWBC_GEN_ADAPTER(fourbar_reversed)
SPWBC_GEN_ADAPTER(knee_leg)
SPWBC_GEN_ADAPTER(ankle)
SPWBC_GEN_ADAPTER(ball_weld)
SPWBC_GEN_ADAPTER(ankle_rotated_motors)
#undef SPWBC_GEN_ADAPTER

// Tolerances: ~10x the worst error measured (Release, g++-12): H, C+g ≈ 1e-16…1e-15 (MuJoCo and
// we sum in different orders), J_l ≈ 1e-16, closure residual in MuJoCo ≈ 1e-13 (our solver stops
// at ‖φ‖∞ ≤ 1e-12). The weld rotation rows hold at closed configurations only (MuJoCo's
// quaternion error Jacobian), where the residual 1e-12 bounds their error.
void expectAgreement(const Measured& e, double jtol = 1e-13) {
  EXPECT_LT(e.M, 1e-13);
  EXPECT_LT(e.bias, 1e-12);
  EXPECT_LT(e.J, jtol);
  EXPECT_LT(e.phi, 1e-13);
  EXPECT_LT(e.closure, 1e-11);
}

TEST(CodegenMujoco, PlanarFourBar) {
  static_assert(fourbar::Tree::NV == 3 && fourbar::Loops::NC == 3);
  static_assert(fourbar::Tree::mechanisms[1] == Mechanism::Parallel && fourbar::Tree::mechanisms[3] == Mechanism::Serial);
  Measured e;
  checkAgainstMujoco<fourbar::Tree, fourbar::Loops, fourbar::MujocoIndex>("fourbar.xml", fourbar_gen{}, 100, 0.5, e);
  expectAgreement(e);
  const auto model = fourbar::makeModel();
  EXPECT_EQ(fourbar::makeLoopModel(model).rank_forward, 2);  // planar: 2 of the 3 connect rows
  EXPECT_EQ(model.effortLimit[0], 10.0);                   // |gear 2| x max|ctrlrange -5..4|
  const auto frames = fourbar::makeFrames();
  EXPECT_EQ(frames[fourbar::Frames::rocker_tip].body, fourbar::Bodies::rocker);
}

TEST(CodegenMujoco, PlanarFourBarConnectBodiesReversed) {
  // body1 = rocker, body2 = coupler: the closure is SphericalClosure<rocker, coupler>, and
  // J_l = -efc_J P, φ = -efc_pos hold unchanged (docs/conventions.md).
  static_assert(std::is_same_v<fourbar_reversed::Loops,
                               LoopSet<fourbar_reversed::Tree, SphericalClosure<fourbar_reversed::Bodies::rocker,
                                                                                fourbar_reversed::Bodies::coupler>>>);
  Measured e;
  checkAgainstMujoco<fourbar_reversed::Tree, fourbar_reversed::Loops, fourbar_reversed::MujocoIndex>(
      "fourbar_reversed.xml", fourbar_reversed_gen{}, 100, 0.5, e);
  expectAgreement(e);
}

TEST(CodegenUrdf, FourBarFromUrdfAndLoopFileEqualsTheMjcfOne) {
  // Same mechanism, other path: URDF (MuJoCo's URDF importer; the fixed root link becomes the
  // world) + the loop side file (closure point computed at qpos0 by the tool) vs fourbar.xml.
  using U = fourbar_urdf::Tree;
  static_assert(U::NB == 3 && U::NV == 3 && fourbar_urdf::Loops::NC == 3);
  static_assert(U::actuations[0] == Actuation::Actuated && U::actuations[1] == Actuation::Passive);
  const auto mu = fourbar_urdf::makeModel();
  const auto mx = fourbar::makeModel();
  EXPECT_EQ(mu.effortLimit[0], 10.0);   // <limit effort="10">
  EXPECT_EQ(mu.velocityLimit[0], 5.0);  // <limit velocity="5">
  const auto lu = fourbar_urdf::makeLoopModel(mu);
  const auto lx = fourbar::makeLoopModel(mx);
  EXPECT_EQ(lu.rank_forward, lx.rank_forward);
  static Data<U> du;
  static fourbar::Data dx;
  LoopData<fourbar_urdf::Loops> ldu;
  fourbar::LoopData ldx;
  std::mt19937 rng(spwbc::test::kSeed);
  WorstError w("fourbar URDF vs MJCF: H, C+g, J_l, phi, gamma");
  for (int n = 0; n < 50; ++n) {
    const Vec<3> q = spwbc::test::randomVector<3>(rng, 1.0), v = spwbc::test::randomVector<3>(rng);
    const PairErrors e = compareModels(mu, lu, du, ldu, mx, lx, dx, ldx, q, v);
    w.add(std::max({e.M, e.nle, e.J, e.gamma}));
  }
  EXPECT_LT(w.value(), 1e-13);  // measured ~1e-16 (17-digit numbers through two parsers)
}

TEST(CodegenMujoco, ParallelogramKneeLeg) {
  static_assert(knee_leg::Tree::mechanisms[knee_leg::Bodies::shank] == Mechanism::Serial);
  static_assert(knee_leg::Tree::mechanisms[knee_leg::Bodies::knee_motor] == Mechanism::Parallel);
  Measured e;
  checkAgainstMujoco<knee_leg::Tree, knee_leg::Loops, knee_leg::MujocoIndex>("knee_leg.xml", knee_leg_gen{}, 100, 0.5, e);
  expectAgreement(e);
  const auto model = knee_leg::makeModel();
  EXPECT_EQ(model.effortLimit[knee_leg::Tree::idx_v[knee_leg::Bodies::knee_motor]], 200.0);  // forcerange caps ctrl 300
  // The parallelogram's unit transmission, through the generic loop solver on the generated model.
  static knee_leg::Data data;
  knee_leg::LoopData ld;
  const auto lm = knee_leg::makeLoopModel(model);
  Vec<knee_leg::Tree::NQ> q = knee_leg::referenceConfiguration();
  q[knee_leg::Tree::idx_q[knee_leg::Bodies::knee_motor]] = 1.1;
  q[knee_leg::Tree::idx_q[knee_leg::Bodies::shank]] = 1.0;          // warm start (as from the last tick)
  q[knee_leg::Tree::idx_q[knee_leg::Bodies::knee_coupler]] = -1.0;
  const LoopSolverResult r = solveForwardPosition(model, data, lm, ld, q);
  ASSERT_TRUE(r.ok()) << to_string(r.status) << " " << r.residual << " it " << r.iterations << " rank " << lm.rank_forward;
  EXPECT_NEAR(q[knee_leg::Tree::idx_q[knee_leg::Bodies::shank]], 1.1, 1e-11);
  const auto poly = knee_leg::makeContactPolygons()[knee_leg::Contacts::foot];
  EXPECT_EQ(poly.body, knee_leg::Bodies::shank);
  EXPECT_EQ(poly.n, 4);
}

TEST(CodegenMujoco, Ankle2RSS1UOtherGeometry) {
  static_assert(ankle::Loops::NC == 6 && ankle::Loops::NV_FORWARD == 8 && ankle::Loops::NV_INVERSE == 8);
  Measured e;
  checkAgainstMujoco<ankle::Tree, ankle::Loops, ankle::MujocoIndex>("ankle.xml", ankle_gen{}, 100, 0.4, e);
  expectAgreement(e);
  const auto model = ankle::makeModel();
  EXPECT_EQ(model.effortLimit[ankle::Tree::idx_v[ankle::Bodies::motor_b]], 45.0);  // gear 1.5 x 30
  const auto lm = ankle::makeLoopModel(model);
  EXPECT_EQ(lm.rank_forward, 6);
  EXPECT_EQ(lm.rank_inverse, 6);
}

// Motors that are axis-typed in rotated bodies (ankle_rotated_motors.xml): the generated model
// (JointRevoluteX motors under a rotated placement: the general kernels' path) agrees with MuJoCo,
// and the generator names no Ankle2RSS1U template for it, whose motors sit unrotated in the shank
// with the geometry's shank-frame axis (an alias there built a model turning about the wrong axis).
TEST(CodegenMujoco, AnkleWithRotatedAxisTypedMotors) {
  using T = ankle_rotated_motors::Tree;
  static_assert(std::is_same_v<typename T::template JointAt<ankle_rotated_motors::Bodies::motor_a>, JointRevoluteX>);
  EXPECT_TRUE(ankle_rotated_motors::makeModel().axesMatchJointTypes());
  Measured e;
  checkAgainstMujoco<T, ankle_rotated_motors::Loops, ankle_rotated_motors::MujocoIndex>(
      "ankle_rotated_motors.xml", ankle_rotated_motors_gen{}, 100, 0.4, e);
  expectAgreement(e);
  std::ifstream in(SPWBC_BINARY_DIR "/tests/codegen/spwbc_generated/test_codegen/ankle_rotated_motors.hpp");
  ASSERT_TRUE(in.good());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("2RSS-1U ankle"), std::string::npos);
  EXPECT_NE(text.find("generic closures only"), std::string::npos);
  EXPECT_EQ(text.find("using Ankle0"), std::string::npos);
}

// The generated closed-form ankle: Ankle2RSS1UClosedForm(ankleGeometry0()) against the generic SPIK
// on the same generated model (solveInversePosition with the foot's pitch / roll as targets), on
// the test model whose tilted motor axes and cranks offset along them the geometry has to absorb
// (crank pivot moved along the axis to the tip's circle), and on the same with its U-joint axes
// tilted off y and x. Measured 2026-12-19: 1.5e-11 rad over 200 targets each, the generic
// solver's convergence tolerance; bound 1e-10.
template <class Ns>
void expectClosedFormEqualsGenericSpik(const char* name) {
  using Tree = typename Ns::Tree;
  const auto model = Ns::makeModel();
  const auto lm = Ns::makeLoopModel(model);
  static typename Ns::Data data;
  typename Ns::LoopData ld;
  const Ankle2RSS1UGeometry g = Ns::geometry();
  EXPECT_LT(g.assemblyError(), 1e-12);
  const Ankle2RSS1UClosedForm cf(g);
  std::mt19937 rng(spwbc::test::kSeed + 9);
  std::uniform_real_distribution<Scalar> u(0.0, 1.0);
  WorstError w(std::string(name) + ": closed-form motor angles vs generic SPIK");
  int solved = 0;
  for (int n = 0; n < 200; ++n) {  // targets inside 70 % of the joint ranges
    const Scalar pitch = 0.7 * (g.pitch_limits[0] + (g.pitch_limits[1] - g.pitch_limits[0]) * u(rng));
    const Scalar roll = 0.7 * (g.roll_limits[0] + (g.roll_limits[1] - g.roll_limits[0]) * u(rng));
    Ankle2RSS1UClosedForm::Vec2 theta;
    if (!cf.motorAngles(pitch, roll, theta)) continue;
    Vec<Tree::NQ> q = Ns::referenceConfiguration();
    q[Tree::idx_q[1]] = pitch;  // bodies 1 .. 6: pitch, roll, motor_a, rod_a, motor_b, rod_b
    q[Tree::idx_q[2]] = roll;
    const LoopSolverResult r = solveInversePosition(model, data, lm, ld, q);
    if (!r.ok()) continue;
    ++solved;
    w.add(std::max(std::abs(q[Tree::idx_q[3]] - theta[0]), std::abs(q[Tree::idx_q[5]] - theta[1])));
  }
  EXPECT_GT(solved, 150);
  EXPECT_LT(w.value(), 1e-10);
  // the closed-form actuator Jacobian against central differences of its motor angles (h = 1e-6:
  // truncation ~1e-12, roundoff ~1e-10; measured 3.3e-10 / 3.7e-10; bound 3e-9)
  const Scalar p0 = 0.2, r0 = -0.1, h = 1e-6;
  Ankle2RSS1UClosedForm::Vec2 t0, tp, tm;
  Ankle2RSS1UClosedForm::Mat2 J, Jfd;
  ASSERT_TRUE(cf.motorAngles(p0, r0, t0) && cf.jacobian(p0, r0, t0, J));
  ASSERT_TRUE(cf.motorAngles(p0 + h, r0, tp) && cf.motorAngles(p0 - h, r0, tm));
  Jfd.col(0) = (tp - tm) / (2 * h);
  ASSERT_TRUE(cf.motorAngles(p0, r0 + h, tp) && cf.motorAngles(p0, r0 - h, tm));
  Jfd.col(1) = (tp - tm) / (2 * h);
  std::printf("[ measured ] %s: closed-form J vs central differences %.3g\n", name, (J - Jfd).cwiseAbs().maxCoeff());
  EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 3e-9);
}
#define SPWBC_ANKLE_NS(ns)                                                                  \
  struct ns##_ankle {                                                                       \
    using Tree = ns::Tree;                                                                  \
    using Data = ns::Data;                                                                  \
    using LoopData = ns::LoopData;                                                          \
    static ns::Model makeModel() { return ns::makeModel(); }                                \
    static ns::LoopModel makeLoopModel(const ns::Model& m) { return ns::makeLoopModel(m); } \
    static Vec<ns::Tree::NQ> referenceConfiguration() { return ns::referenceConfiguration(); } \
    static Ankle2RSS1UGeometry geometry() { return ns::ankleGeometry0(); }                  \
  };
SPWBC_ANKLE_NS(ankle)
SPWBC_ANKLE_NS(ankle_tilted)
#undef SPWBC_ANKLE_NS

TEST(Codegen, ClosedFormAnkleGeometryAgreesWithTheGenericSpik) {
  // ankle.xml's U-joint axes are y and x (axis-typed joints), its motor axes are not coordinate
  // axes of their frames; the tilted ankle's axes are none (run-time-axis joints throughout).
  static_assert(std::is_same_v<ankle::Ankle0, Ankle2RSS1U<0, 1, JointRevoluteY, JointRevoluteX, JointRevolute>> &&
                std::is_same_v<ankle_tilted::Ankle0, Ankle2RSS1U<0, 1>>);
  static_assert(ankle::Bodies::ankle_pitch == 1 && ankle::Bodies::motor_a == 3 && ankle::Bodies::motor_b == 5);
  expectClosedFormEqualsGenericSpik<ankle_ankle>("ankle.xml");
  expectClosedFormEqualsGenericSpik<ankle_tilted_ankle>("ankle_tilted.xml");
  EXPECT_GT((ankle_tilted::ankleGeometry0().pitch_axis - Vector3::UnitY()).norm(), 0.1);  // really tilted
  EXPECT_GT((ankle_tilted::ankleGeometry0().roll_axis - Vector3::UnitX()).norm(), 0.1);
}

// The reference biped's ankles round-trip: models/biped.xml -> generated ankleGeometry0/1 = the
// hand-written Ankle2RSS1UGeometry of robots::bipedGeometry() (MJCF's %.17g numbers: measured
// 1.7e-17; bound 1e-14).
TEST(Codegen, GeneratedBipedAnkleGeometryIsTheReferenceOne) {
  static_assert(std::is_same_v<gen_biped::Ankle0, robots::BipedAnkleL> && std::is_same_v<gen_biped::Ankle1, robots::BipedAnkleR>);
  const robots::BipedGeometry ref = robots::bipedGeometry();
  const Ankle2RSS1UGeometry gen[2] = {gen_biped::ankleGeometry0(), gen_biped::ankleGeometry1()};
  Scalar worst = 0;
  for (int s = 0; s < 2; ++s) {
    const Ankle2RSS1UGeometry &a = ref.ankle[s], &b = gen[s];
    worst = std::max(worst, (a.ujoint - b.ujoint).cwiseAbs().maxCoeff());
    for (int i = 0; i < 2; ++i) {
      worst = std::max(worst, (a.crank_pivot[i] - b.crank_pivot[i]).cwiseAbs().maxCoeff());
      worst = std::max(worst, (a.crank_axis[i] - b.crank_axis[i]).cwiseAbs().maxCoeff());
      worst = std::max(worst, (a.crank_zero_dir[i] - b.crank_zero_dir[i]).cwiseAbs().maxCoeff());
      worst = std::max(worst, (a.foot_attach[i] - b.foot_attach[i]).cwiseAbs().maxCoeff());
      worst = std::max(worst, std::abs(a.crank_length[i] - b.crank_length[i]));
      worst = std::max(worst, std::abs(a.rod_length[i] - b.rod_length[i]));
      worst = std::max(worst, std::abs(a.motor_limits[i][0] - b.motor_limits[i][0]));
      worst = std::max(worst, std::abs(a.motor_limits[i][1] - b.motor_limits[i][1]));
      worst = std::max(worst, std::abs(a.pitch_limits[i] - b.pitch_limits[i]));
      worst = std::max(worst, std::abs(a.roll_limits[i] - b.roll_limits[i]));
    }
  }
  std::printf("[ measured ] generated vs hand-written biped ankle geometry: %.3g\n", worst);
  EXPECT_LT(worst, 1e-14);
}

// The generated index maps of the biped (free-flyer base, ball joints) against the name lookup of
// the same MJCF: the state map initialised either way has the same addresses, and converts a
// random state to the same qpos / qvel (exactly).
TEST(CodegenMujoco, GeneratedIndexEqualsTheNameLookup) {
  char err[1024] = "";
  mjModel* m = mj_loadXML((std::string(SPWBC_SOURCE_DIR) + "/models/biped.xml").c_str(), nullptr, err, sizeof(err));
  ASSERT_NE(m, nullptr) << err;
  const auto model = robots::makeBipedModel();
  sim::MujocoStateMap<robots::BipedTree> by_name, by_index;
  std::string e1, e2;
  ASSERT_TRUE(by_name.init(m, model, &e1)) << e1;
  ASSERT_TRUE(by_index.initFromIndex<gen_biped::MujocoIndex>(m, &e2)) << e2;
  for (int i = 0; i < robots::BipedTree::NB; ++i) {
    EXPECT_EQ(by_name.body(i), by_index.body(i)) << i;
    EXPECT_EQ(by_name.qposAdr(i), by_index.qposAdr(i)) << i;
    EXPECT_EQ(by_name.dofAdr(i), by_index.dofAdr(i)) << i;
  }
  std::mt19937 rng(spwbc::test::kSeed + 11);
  Vec<39> q;
  randomConfiguration(model, rng, q);
  const Vec<34> v = spwbc::test::randomVector<34>(rng);
  std::vector<mjtNum> qp1(std::size_t(m->nq)), qv1(std::size_t(m->nv)), qp2(qp1), qv2(qv1);
  by_name.toMujoco(q, v, qp1.data(), qv1.data());
  by_index.toMujoco(q, v, qp2.data(), qv2.data());
  EXPECT_EQ(qp1, qp2);
  EXPECT_EQ(qv1, qv2);
  // a model the header was not generated from is refused
  mjModel* other = mj_loadXML((std::string(SPWBC_SOURCE_DIR) + "/tests/codegen/ankle.xml").c_str(), nullptr, err, sizeof(err));
  ASSERT_NE(other, nullptr) << err;
  EXPECT_FALSE(by_index.initFromIndex<gen_biped::MujocoIndex>(other, &e2));
  mj_deleteModel(other);
  mj_deleteModel(m);
}

// A generated robot runs in the MuJoCo backend: its description names the generated MujocoIndex
// (the state map comes from it, the motors are found by the joints they drive), and on
// models/biped.xml it moves exactly as the hand-written biped under the same commands and push.
struct GeneratedBiped {
  using Tree = gen_biped::Tree;
  using Loops = gen_biped::Loops;
  using MujocoIndex = gen_biped::MujocoIndex;
  static Model<Tree> model() { return gen_biped::makeModel(); }
};
TEST(CodegenMujoco, GeneratedRobotRunsInTheMujocoBackend) {
  const std::string path = std::string(SPWBC_SOURCE_DIR) + "/models/biped.xml";
  sim::MujocoBackendT<GeneratedBiped> gen(path);
  ASSERT_TRUE(gen.ok()) << gen.error();
  sim::MujocoBackend ref(path);
  ASSERT_TRUE(ref.ok()) << ref.error();
  constexpr int NA = gen_biped::Tree::NV_ACTUATED;
  static_assert(NA == robots::BipedTree::NV_ACTUATED);
  hardware::JointCommandT<NA> c;
  for (int i = 0; i < NA; ++i) {
    c.q_des[i] = 0.02 * (i % 3);
    c.kp[i] = 400;
    c.kd[i] = 8;
    c.tau_ff[i] = 1.0 - 0.2 * i;
  }
  gen.write(c);
  ref.write(c);
  gen.applyImpulse(0, Vector3(5, 3, -2), 0.02);
  ref.applyImpulse(0, Vector3(5, 3, -2), 0.02);
  WorstError w("generated vs hand-written robot in the backend: q, v");
  for (int k = 0; k < 200; ++k) {
    gen.step();
    ref.step();
    Vec<39> q1, q2;
    Vec<34> v1, v2;
    gen.trueState(q1, v1);
    ref.trueState(q2, v2);
    w.add(std::max((q1 - q2).cwiseAbs().maxCoeff(), (v1 - v2).cwiseAbs().maxCoeff()));
    const auto r1 = gen.read(), r2 = ref.read();
    ASSERT_EQ(r1.q_act, r2.q_act) << k;
  }
  EXPECT_LE(w.value(), 1e-12);  // measured 0: the same MuJoCo model, the same torques
}

TEST(CodegenMujoco, BallJointAndHingeChainClosedByWeld) {
  static_assert(ball_weld::Loops::NC == 6 && ball_weld::Loops::NV_FORWARD == 6);
  Measured e;
  checkAgainstMujoco<ball_weld::Tree, ball_weld::Loops, ball_weld::MujocoIndex>("ball_weld.xml", ball_weld_gen{}, 100, 0.3, e);
  expectAgreement(e, 1e-11);
  const auto model = ball_weld::makeModel();
  EXPECT_EQ(ball_weld::makeLoopModel(model).rank_forward, 6);
  EXPECT_NEAR(model.gravity.x(), 0.5, 0);
}

}  // namespace
