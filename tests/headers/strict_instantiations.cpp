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
  const Vector3 c = jacobianCenterOfMass(model, data, q);
  return J.sum() + b.sum() + c.sum() + data.M.sum() + dv.sum();
}
[[maybe_unused]] double instantiateController() {
  // the generic controller template on the biped (RD, its four contact modes; tests/wbc builds the rest)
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
}  // namespace

int spwbc_strict_instantiations_marker() { return instantiateDynamics() + instantiateController() > 0 ? 1 : 0; }
