// Compile-time tree bookkeeping, Lie-group configuration operations and the reference biped.
#include <gtest/gtest.h>

#include "random_state.hpp"
#include "spwbc/algorithms.hpp"
#include "spwbc/robots/biped.hpp"

using namespace spwbc;
using namespace spwbc::test;
using robots::BipedTree;

// A small tree with every joint kind to check the compile-time tables by hand.
using MixedTree = Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>,   // v 0..5
                       Link<JointRevolute, 0>,                            // v 6
                       Link<JointFixed, 1>,                               // -
                       Link<JointSpherical, 2, Actuation::Passive, Mechanism::Parallel>,  // v 7..9
                       Link<JointRevolute, 0, Actuation::Actuated, Mechanism::Parallel>>; // v 10

static_assert(MixedTree::NB == 5 && MixedTree::NQ == 7 + 1 + 0 + 4 + 1 && MixedTree::NV == 11);
static_assert(MixedTree::idx_v[3] == 7 && MixedTree::idx_q[3] == 8 && MixedTree::idx_v[4] == 10);
static_assert(MixedTree::NV_BASE == 6 && MixedTree::NV_ACTUATED == 2 && MixedTree::NV_PASSIVE == 3);
static_assert(MixedTree::NV_SERIAL == 1 && MixedTree::NV_PARALLEL == 4);
static_assert(MixedTree::actuated_v[0] == 6 && MixedTree::actuated_v[1] == 10);
static_assert(MixedTree::passive_v[0] == 7 && MixedTree::passive_v[2] == 9);
static_assert(MixedTree::base_serial_v.size() == 7 && MixedTree::base_serial_v[6] == 6);
static_assert(MixedTree::supports(1, 3) && !MixedTree::supports(4, 3) && MixedTree::supports(0, 4));
static_assert(MixedTree::support[3][9] && MixedTree::support[3][6] && !MixedTree::support[3][10]);
// parent_v by hand: inside a joint the previous DoF; across bodies the last DoF of the nearest
// ancestor with DoFs (the fixed body 2 is skipped); -1 at the root.
static_assert(MixedTree::parent_v == std::array<int, 11>{-1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 5});

// Walking k, parent_v[k], ... visits exactly the DoFs j <= k that move DoF k's body (the CRBA's
// ancestor walk), checked against the support table.
template <class T>
constexpr bool parentWalksMatchSupport() {
  for (int k = 0; k < T::NV; ++k) {
    std::array<bool, std::size_t(T::NV)> seen{};
    int count = 0;
    for (int j = k; j >= 0; j = T::parent_v[std::size_t(j)]) {
      if (j > k || seen[std::size_t(j)]) return false;
      seen[std::size_t(j)] = true;
      ++count;
    }
    const int b = T::bodyOfV(k);
    for (int j = 0; j < T::NV; ++j)
      if (seen[std::size_t(j)] != (j <= k && T::support[std::size_t(b)][std::size_t(j)])) return false;
    if (count == 0) return false;
  }
  return true;
}
static_assert(parentWalksMatchSupport<MixedTree>() && parentWalksMatchSupport<BipedTree>());

// The distinct joint types (first occurrence order) and each body's index into them (visitJoint).
static_assert(std::is_same_v<MixedTree::JointTypes,
                             detail::TypeList<JointFreeFlyer, JointRevolute, JointFixed, JointSpherical>>);
static_assert(MixedTree::joint_type == std::array<int, 5>{0, 1, 2, 3, 1});
static_assert(std::is_same_v<BipedTree::JointTypes, detail::TypeList<JointFreeFlyer, JointRevoluteZ, JointRevoluteX,
                                                                     JointRevoluteY, JointSpherical>>);

TEST(Model, VisitJointCallsEachBodysJointType) {
  std::array<JointKind, MixedTree::NB> seen{};
  std::array<int, MixedTree::NB> nv{};
  for (int i = 0; i < MixedTree::NB; ++i)
    visitJoint<MixedTree>(i, [&](auto J) {
      using JT = typename decltype(J)::type;
      seen[std::size_t(i)] = JT::kind;
      nv[std::size_t(i)] = JT::NV;
    });
  EXPECT_EQ(seen, MixedTree::kinds);
  EXPECT_EQ(nv, MixedTree::nvs);
}

// The biped: 6 + 2 x (6 serial + 2 motors + 2 x 3 ball) = 34, 12 actuated DoFs.
static_assert(BipedTree::base_serial_v.size() == 18, "RD-WBC accelerations: 6 base + 12 serial");
static_assert(BipedTree::parallel_v.size() == 16, "FD - RD variables = 16 (Table V)");

// Ball and free-flyer joints take the rotation of q / |q| for a quaternion of any norm (one division,
// no square root: detail::rotationOfQuaternion), against Eigen's normalized().toRotationMatrix().
TEST(Model, BallAndFreeFlyerRotationIsThatOfTheNormalisedQuaternion) {
  std::mt19937 rng(kSeed + 5);
  std::uniform_real_distribution<double> log_norm(-3.0, 3.0);
  WorstError e_R("rotation vs Eigen's normalized quaternion"), e_orth("RᵀR - 1");
  for (int k = 0; k < 4000; ++k) {
    Vector4 q4 = randomVector<4>(rng, 1.0).normalized();
    if (k % 2) q4 *= std::pow(10.0, log_norm(rng));  // norms 1e-3 ... 1e3; even k: unit
    const Matrix3 Rref = Quaternion(q4[3], q4[0], q4[1], q4[2]).normalized().toRotationMatrix();
    Matrix3 R;
    JointSpherical::rotation(Vector3::UnitZ(), q4, R);
    Vec<7> qf;
    qf << randomVector<3>(rng, 1.0), q4;
    const SE3 M = JointFreeFlyer::transform(Vector3::UnitZ(), qf);
    e_R.add((R - Rref).cwiseAbs().maxCoeff());
    e_R.add((M.R - Rref).cwiseAbs().maxCoeff() + (M.p - qf.head<3>()).norm());
    e_orth.add((R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff());
  }
  // Measured 2026-12-22: 8.9e-16 against Eigen (a few ulps: the normalisation is rounded
  // differently), RᵀR - 1 1.3e-15; bounds ~4-6x.
  EXPECT_LE(e_R.value(), 5e-15);
  EXPECT_LE(e_orth.value(), 5e-15);
  // q = 0 and |q| below 1.5e-154: the identity, as Eigen's normalized() (which leaves 0 as it is)
  // then toRotationMatrix gives for 0; never NaN.
  for (const Scalar scale : {0.0, 1e-160, 1e-200}) {
    Matrix3 R;
    JointSpherical::rotation(Vector3::UnitZ(), Vector4(0.3, -0.5, 0.1, 0.8) * scale, R);
    EXPECT_EQ(R, Matrix3::Identity()) << scale;
  }
  Matrix3 R;
  JointSpherical::rotation(Vector3::UnitZ(), Vector4(0.3, -0.5, 0.1, 0.8) * 1e-150, R);
  EXPECT_LE((R - Quaternion(0.8, 0.3, -0.5, 0.1).normalized().toRotationMatrix()).cwiseAbs().maxCoeff(), 5e-15);
}

TEST(Model, IntegrateDifferenceRoundTrip) {
  const auto model = robots::makeBipedModel();
  std::mt19937 rng(kSeed);
  WorstError e("difference(q, integrate(q, v)) - v");
  for (int k = 0; k < 200; ++k) {
    Vec<39> q, q1;
    randomConfiguration(model, rng, q);
    const Vec<34> v = randomVector<34>(rng, 1.0);
    integrate(model, q, v, q1);
    Vec<34> d;
    difference(model, q, q1, d);
    e.add((d - v).norm());
  }
  EXPECT_LT(e.value(), 1e-12);
}

TEST(Model, RandomConfigurationsWithinLimitsAndNormalized) {
  const auto model = robots::makeBipedModel();
  std::mt19937 rng(kSeed);
  for (int k = 0; k < 200; ++k) {
    Vec<39> q;
    randomConfiguration(model, rng, q);
    for (int i = 0; i < 39; ++i) {
      EXPECT_GE(q[i], model.lowerPositionLimit[i] - 1e-15);
      EXPECT_LE(q[i], model.upperPositionLimit[i] + 1e-15);
    }
    EXPECT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-14);
    for (int b : {8, 10, 18, 20}) EXPECT_NEAR(q.segment<4>(BipedTree::idx_q[std::size_t(b)]).norm(), 1.0, 1e-14);
  }
}

TEST(Model, IntegrateIsTheExponentialOfVelocity) {
  // FK of q ⊕ εv against the body velocity from forwardKinematics: Local-frame angular velocity.
  const auto model = robots::makeBipedModel();
  robots::BipedData data;
  std::mt19937 rng(kSeed);
  WorstError e("d/dε FK(q ⊕ εv) vs body velocity");
  for (int k = 0; k < 50; ++k) {
    Vec<39> q, qp, qm;
    randomConfiguration(model, rng, q);
    const Vec<34> v = randomVector<34>(rng);
    const Scalar h = 1e-6;
    qp = flow(model, q, v, h);
    qm = flow(model, q, v, -h);
    forwardKinematics(model, data, qp);
    const auto Tp = data.oMi;
    forwardKinematics(model, data, qm);
    const auto Tm = data.oMi;
    forwardKinematics(model, data, q, v);
    for (int b = 0; b < 21; ++b) {
      const auto i = std::size_t(b);
      const Vector3 w_fd = log3(Tm[i].R.transpose() * Tp[i].R) / (2 * h);
      const Vector3 pdot = (Tp[i].p - Tm[i].p) / (2 * h);
      e.add((w_fd - data.v[i].head<3>()).norm());
      e.add((data.oMi[i].R.transpose() * pdot - data.v[i].tail<3>()).norm());
    }
  }
  EXPECT_LT(e.value(), 1e-7);
}

TEST(Biped, SizesMassAndLimits) {
  const auto model = robots::makeBipedModel();
  EXPECT_NEAR(model.totalMass(), 60.0, 1e-9);
  EXPECT_EQ(model.bodyId("l_knee"), 4);
  EXPECT_EQ(model.bodyId("r_rod_b"), 20);
  EXPECT_EQ(model.bodyId("nope"), -1);
  Scalar legs = 0;
  for (int b = 1; b < 21; ++b) legs += model.inertia[std::size_t(b)].m;
  EXPECT_NEAR(legs, 24.2, 1e-9);
  for (int k : BipedTree::actuated_v) EXPECT_GT(model.effortLimit[k], 0.0);
  for (int k : BipedTree::passive_v) EXPECT_EQ(model.effortLimit[k], 0.0);
  EXPECT_EQ(model.effortLimit[BipedTree::idx_v[4]], 200.0);   // knee
  EXPECT_EQ(model.effortLimit[BipedTree::idx_v[7]], 60.0);    // ankle motor
  EXPECT_EQ(model.effortLimit[BipedTree::idx_v[3]], 150.0);   // hip pitch
  // rods and cranks are light next to the foot (Fig. 1)
  EXPECT_LT(model.inertia[8].m, 0.1 * model.inertia[6].m);
}

TEST(Biped, AssembledAtNeutralAndStandsOnTheFloor) {
  // The loop closures hold at q0: each rod's far end coincides with its foot attachment point.
  const auto model = robots::makeBipedModel();
  const auto geo = robots::bipedGeometry();
  robots::BipedData data;
  const Vec<39> q = robots::bipedStandingConfiguration();
  forwardKinematics(model, data, q);
  using B = robots::BipedBodies;
  for (int s = 0; s < 2; ++s) {
    for (int r = 0; r < 2; ++r) {
      const int rod = r == 0 ? B::rod_a[s] : B::rod_b[s];
      const Vector3 end = data.oMi[std::size_t(rod)].actPoint(Vector3(0, 0, -geo.ankle[s].rod_length[r]));
      const Vector3 att = data.oMi[std::size_t(B::foot[s])].actPoint(geo.ankle[s].foot_attach[r]);
      EXPECT_LT((end - att).norm(), 1e-15) << "side " << s << " rod " << r;
      EXPECT_GE(geo.ankle[s].rod_length[r], 0.2);
      EXPECT_LE(geo.ankle[s].rod_length[r], 0.34);
    }
    for (const auto& v : geo.foot_vertices)
      EXPECT_NEAR(data.oMi[std::size_t(B::foot[s])].actPoint(v).z(), 0.0, 1e-15);
  }
  const Vector3 com = centerOfMass(model, data, q);
  EXPECT_NEAR(com.x(), 0.0, 0.05);
  EXPECT_NEAR(com.y(), 0.0, 1e-12);
  EXPECT_GT(com.z(), 0.8);
}
