// Instantiates the templates of every layer on the reference biped so that the strict flags check
// (-fno-exceptions -fno-rtti -Wall -Wextra -Werror) sees real code, not just declarations.
// New layers add their instantiations here.
#include <random>

#include "spwbc/algorithms.hpp"
#include "spwbc/model.hpp"
#include "spwbc/robots/biped.hpp"
#include "spwbc/spatial.hpp"
#include "spwbc/robots/biped_stance.hpp"
#include "spwbc/robots/biped_wbc.hpp"
#include "spwbc/estimation/estimation.hpp"

namespace {
using namespace spwbc;
[[maybe_unused]] double instantiateDynamics() {
  static const auto model = robots::makeBipedModel();
  static robots::BipedData data;
  std::mt19937 rng(1);
  Vec<39> q, q1;
  randomConfiguration(model, rng, q);
  const Vec<34> v = Vec<34>::Constant(0.1), a = Vec<34>::Constant(0.2);
  Vec<34> dv;
  integrate(model, q, v, q1);
  difference(model, q, q1, dv);
  normalize(model, q1);
  forwardKinematics(model, data, q, v, a);
  computeJointJacobians(model, data, q);
  Mat<6, 34> J;
  getFrameJacobian(model, data, 6, SE3(), ReferenceFrame::LocalWorldAligned, J);
  computeBiasAccelerations(model, data, q, v);
  const Motion b = frameBiasAcceleration(model, data, 6, SE3(), ReferenceFrame::Local);
  rnea(model, data, q, v, a);
  nonLinearEffects(model, data, q, v);
  computeGeneralizedGravity(model, data, q);
  crba(model, data, q);
  computeAllTerms(model, data, q, v);
  // The axis-typed revolute joints and their kernels.
  using AxisTree = Tree<Link<JointFreeFlyer, -1, Actuation::Unactuated>, Link<JointRevoluteX, 0>,
                        Link<JointRevoluteY, 1>, Link<JointRevoluteZ, 2>, Link<JointSpherical, 3>>;
  static const Model<AxisTree> axis_model;
  static Data<AxisTree> axis_data;
  const Vec<AxisTree::NQ> qa = neutral(axis_model);
  const Vec<AxisTree::NV> va = Vec<AxisTree::NV>::Constant(0.1);
  computeAllTerms(axis_model, axis_data, qa, va);
  rnea(axis_model, axis_data, qa, va, va);
  const Vector3 c = jacobianCenterOfMass(model, data, q);
  return J.sum() + b.sum() + c.sum() + data.M.sum() + dv.sum() + axis_data.M.sum();
}
#if defined(__GNUC__) && !defined(__clang__)
// Clang compiles the six reference controllers with these flags in the build itself
// (examples/reference_controllers; scripts/test.sh builds with Clang); GCC checks one here, RD on
// the biped (its four contact modes). FD and DMC on top cost another 85 s of GCC front end.
[[maybe_unused]] double instantiateController() {
  static const auto model = robots::makeBipedModel();
  static const auto loops = robots::makeBipedLoopModel(model);
  static robots::BipedRdWbc rd(model, loops, robots::bipedParameters());
  static robots::BipedData data;
  Vec<39> q;
  robots::bipedCrouchedConfiguration(model, loops, q);
  const auto ref = wbc::holdReferences(model, data, robots::bipedParameters(), q);
  robots::WbcOutput out;
  rd.tick(q, Vec<34>::Zero(), ref, out);
  return out.tau.sum();
}
#else
[[maybe_unused]] double instantiateController() { return 0; }
#endif
[[maybe_unused]] double instantiateEstimation() {
  static const auto model = robots::makeBipedModel();
  static const auto lm = robots::makeBipedLoopModel(model);
  static robots::BipedData data;
  static robots::BipedLoopData ld;
  static estimation::FootKinematicsData<robots::BipedLoops> kd;
  static estimation::BloeschEkf<2> ekf;
  Vec<39> q = robots::bipedStandingConfiguration();
  Vec<34> v = Vec<34>::Zero();
  const std::array<Vector3, 2> sole{Vector3(0.03, 0, -0.06), Vector3(0.03, 0, -0.06)};
  std::array<Vector3, 2> s{};
  std::array<Mat<3, 12>, 2> J{};
  estimation::footKinematics(model, data, lm, ld, q, std::array<int, 2>{6, 16}, sole, kd, s, J);
  ekf.initialize(q.head<3>(), Matrix3::Identity());
  ekf.predict(hardware::ImuReading{}, 1e-3);
  for (int i = 0; i < 2; ++i) ekf.update(i, true, s[std::size_t(i)], J[std::size_t(i)], Vec<12>::Constant(1e-4));
  ekf.writeBase(q, v);
  static estimation::SoleRotationGate<2> gate;
  const bool still = gate.update({Matrix3::Identity(), Matrix3::Identity()}, 1e-3)[0];
  return q.sum() + ekf.covariance().trace() + (still ? 1 : 0);
}
}  // namespace

int spwbc_strict_instantiations_marker() {
  return instantiateDynamics() + instantiateController() + instantiateEstimation() > 0 ? 1 : 0;
}
