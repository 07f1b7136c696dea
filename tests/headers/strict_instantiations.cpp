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
[[maybe_unused]] double instantiateController() {
  // the RD-WBC task stack and HQP of one phase (one instantiation keeps this test's compile short;
  // tests/wbc builds all twelve)
  static wbc::PhaseProblem<robots::BipedTree, robots::BipedLoops::NC, wbc::ContactPhase::DS, wbc::Formulation::RD> pb;
  static wbc::WbcKinematics<34, 12> kin;
  const Vec<12> lim = Vec<12>::Constant(100);
  pb.solve(kin, wbc::WbcReferences{}, wbc::WbcSettings{}, -lim, lim, 0.6);
  return pb.tau.sum();
}
}  // namespace

int spwbc_strict_instantiations_marker() { return instantiateDynamics() + instantiateController() > 0 ? 1 : 0; }
