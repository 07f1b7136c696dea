// The serial model and mechanism map that DMC derives from the full description
// (wbc/serial_model.hpp), against independent references: the 2RSS-1U closed form of Zhou &
// Tsagarakis (loops/ankle_2rss1u.hpp: written from the geometry alone) for the mechanism Jacobian
// and the serial torque box, and mass / centre-of-mass conservation of the lumping.
#include <gtest/gtest.h>

#include "wbc_fixture.hpp"

// The file's own scope: the layer's tests share one unity-built translation unit.
namespace test_serial_model {

using namespace spwbc;
using namespace spwbc::test;
using namespace spwbc::robots;

using Map = wbc::MechanismMap<BipedLoops>;
using ST = wbc::SerialTree<BipedLoops>;
static_assert(Map::NS == 4 && Map::NAP == 4 && Map::NP == 16);
// The serial tree keeps the pelvis and the legs' serial bodies in order; ankle pitch / roll become actuated.
static_assert(ST::full_to_serial[6] == 6 && ST::full_to_serial[7] == -1 && ST::full_to_serial[16] == 12);
static_assert(ST::type::actuations[5] == Actuation::Actuated && ST::type::actuations[12] == Actuation::Actuated);

TEST(SerialModel, MechanismJacobianMatchesTheClosedFormAnkle) {
  static WbcFixture f;
  const Ankle2RSS1UClosedForm cf[2] = {Ankle2RSS1UClosedForm(bipedAnkleGeometry(0, f.model)),
                                       Ankle2RSS1UClosedForm(bipedAnkleGeometry(1, f.model))};
  WorstError err("M (loop Jacobian) vs closed-form 2RSS-1U Jacobian");
  WorstError errt("motor torques M^-T tau vs closed-form J^-T tau [N m]");
  Map map;
  int n = 0;
  for (int k = 0; k < 30; ++k) {
    Vec<39> q;
    Vec<34> v;
    if (!f.randomClosedState(q, v, 0.3)) continue;
    ++n;
    computeJointJacobians(f.model, f.data, q);
    computeLoopJacobian(f.model, f.data, f.loops, f.ld);
    ASSERT_TRUE(map.compute(f.loops, f.ld));
    // serial_v order: l pitch, l roll, r pitch, r roll; motor_v: l motor a, b, r motor a, b
    Vec<4> ts(10.0, -5.0, 3.0, 7.0), tm;
    ASSERT_TRUE(map.motorTorques(ts, tm));
    for (int s = 0; s < 2; ++s) {
      Eigen::Matrix<Scalar, 2, 2> J;
      const Eigen::Matrix<Scalar, 2, 1> th(q[BipedAnkleIndex::q_motor_a(s)], q[BipedAnkleIndex::q_motor_b(s)]);
      ASSERT_TRUE(cf[s].jacobian(q[BipedAnkleIndex::q_pitch(s)], q[BipedAnkleIndex::q_roll(s)], th, J));
      err.add((map.M.block<2, 2>(2 * s, 2 * s) - J).norm() / J.norm());
      const Scalar cross = map.M.block<2, 2>(2 * s, 2 * (1 - s)).norm();  // the ankles are decoupled
      EXPECT_LT(cross, 1e-12);
      Eigen::Matrix<Scalar, 2, 1> ref;
      ASSERT_TRUE(cf[s].motorTorques(q[BipedAnkleIndex::q_pitch(s)], q[BipedAnkleIndex::q_roll(s)], th,
                                     ts.segment<2>(2 * s), ref));
      errt.add((tm.segment<2>(2 * s) - ref).norm());
    }
  }
  EXPECT_GE(n, 20);
  // measured 2e-15 relative: both are exact, the tolerance leaves room for the loop solver's 1e-12 closure
  EXPECT_LT(err.value(), 1e-9);
  EXPECT_LT(errt.value(), 1e-8);
}

TEST(SerialModel, LumpingKeepsMassAndCentreOfMassAndTheTorqueBoxIsTheClosedFormOne) {
  static WbcFixture f;
  static BipedData data;
  static BipedLoopData ld;
  static Model<ST::type> serial;
  const Vec<39> q0 = neutral(f.model);
  ASSERT_TRUE(wbc::makeSerialModel<BipedDescription>(f.model, f.loops, data, ld, q0, serial));
  EXPECT_NEAR(serial.totalMass(), f.model.totalMass(), 1e-12);
  static Data<ST::type> sdata;
  Vec<ST::type::NQ> qs;
  Vec<ST::type::NV> vs;
  wbc::serialState<BipedLoops>(q0, Vec<34>::Zero(), qs, vs);
  const Vector3 c_full = centerOfMass(f.model, data, q0), c_serial = centerOfMass(serial, sdata, qs);
  EXPECT_LT((c_full - c_serial).norm(), 1e-14);
  // serial box |τ_S,k| ≤ Σ_i |J_ik| τ̄ with the closed-form Jacobian at the neutral pose
  for (int s = 0; s < 2; ++s) {
    const Ankle2RSS1UClosedForm cf(bipedAnkleGeometry(s, f.model));
    Eigen::Matrix<Scalar, 2, 1> th;
    Eigen::Matrix<Scalar, 2, 2> J;
    ASSERT_TRUE(cf.motorAngles(0, 0, th) && cf.jacobian(0, 0, th, J));
    const Scalar tbar = f.model.effortLimit[BipedAnkleIndex::v_motor_a(s)];
    const Eigen::Matrix<Scalar, 2, 1> box = tbar * J.cwiseAbs().colwise().sum().transpose();
    const int pitch_body = ST::full_to_serial[std::size_t(BipedBodies::ankle_pitch[s])];
    EXPECT_NEAR(serial.effortLimit[ST::type::idx_v[std::size_t(pitch_body)]], box[0], 1e-9);
    EXPECT_NEAR(serial.effortLimit[ST::type::idx_v[std::size_t(pitch_body) + 1]], box[1], 1e-9);
  }
}
}  // namespace test_serial_model
