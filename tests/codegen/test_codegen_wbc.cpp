// The last step of "bring your own robot" (docs/model.md): a robot generated from its MJCF runs in
// the generic WBC. The description is written the way a user would (docs/wbc.md, "Add your own
// robot"): the generated Tree, Loops and Bodies ids, RobotParameters filled from the generated
// contact polygons (sole frame at the vertices' centre) and the MJCF's friction. On models/biped.xml
// it must give the hand-written reference biped's controller: the RD-WBC tick on the same states
// (crouched, and three random stance-like perturbations of it) returns the same status and the same
// motor torques as robots::BipedRdWbc (compiled in spwbc_reference_controllers).
#include <gtest/gtest.h>

#include <random>

#include "gen_biped.hpp"
#include "reference_controllers.hpp"
#include "spwbc/robots/biped_stance.hpp"
#include "spwbc/wbc/hold_references.hpp"
#include "spwbc/wbc/controller.hpp"
#include "test_utils.hpp"

namespace {
using namespace spwbc;
using spwbc::test::WorstError;

struct GeneratedBiped {
  using Tree = gen_biped::Tree;
  using Loops = gen_biped::Loops;
  using B = gen_biped::Bodies;
  using Frames = wbc::FrameList<wbc::Frame<B::pelvis>, wbc::Frame<B::l_ankle_roll>, wbc::Frame<B::r_ankle_roll>>;
  using Contacts = wbc::ContactList<wbc::PolygonContact<1, 4>, wbc::PolygonContact<2, 4>>;
  using Modes = wbc::BipedalModes;
};

wbc::RobotParameters<GeneratedBiped> generatedParameters() {
  const auto polygons = gen_biped::makeContactPolygons();
  wbc::RobotParameters<GeneratedBiped> p;
  p.frame_name = {"pelvis", "l_sole", "r_sole"};
  for (int s = 0; s < 2; ++s) {
    const auto& poly = polygons[std::size_t(s)];
    EXPECT_EQ(poly.body, s == 0 ? GeneratedBiped::B::l_ankle_roll : GeneratedBiped::B::r_ankle_roll);
    Vector3 centre = Vector3::Zero();
    for (int i = 0; i < poly.n; ++i) centre += poly.vertices[std::size_t(i)] / poly.n;
    p.frame_placement[std::size_t(1 + s)] = SE3(Matrix3::Identity(), centre);
    for (int i = 0; i < 4; ++i) p.vertices[std::size_t(s)][std::size_t(i)] = poly.vertices[std::size_t(i)] - centre;
    p.friction[std::size_t(s)] = 0.6;  // models/biped.xml: friction="0.6 ..." of the floor and soles
  }
  return p;
}

TEST(CodegenWbc, GeneratedBipedRunsInTheWbcAsTheReferenceBiped) {
  const auto gen_model = gen_biped::makeModel();
  const auto gen_loops = gen_biped::makeLoopModel(gen_model);
  const auto gen_params = generatedParameters();
  static wbc::Wbc<GeneratedBiped, wbc::Formulation::RD, wbc::TableIStack<0>> gen(gen_model, gen_loops, gen_params);
  static Data<GeneratedBiped::Tree> gen_data;

  const auto model = robots::makeBipedModel();
  const auto loops = robots::makeBipedLoopModel(model);
  const auto params = robots::bipedParameters();
  static robots::BipedRdWbc ref(model, loops, params);
  static robots::BipedData data;

  Vec<39> q0;
  ASSERT_TRUE(robots::bipedCrouchedConfiguration(model, loops, q0));
  std::mt19937 rng(spwbc::test::kSeed + 31);
  std::normal_distribution<double> n(0, 1);
  const auto ref_refs = wbc::holdReferences(model, data, params, q0);
  const auto gen_refs = wbc::holdReferences(gen_model, gen_data, gen_params, q0);
  WorstError w("generated vs reference RD-WBC motor torques [N m]");
  for (int k = 0; k < 4; ++k) {
    Vec<39> q = q0;
    Vec<34> v = Vec<34>::Zero();
    if (k > 0) {  // base velocity and a pelvis offset: a non-trivial body task, loops still closed
      for (int i = 0; i < 6; ++i) v[i] = 0.05 * n(rng);
      q[2] += 0.01 * n(rng);
    }
    robots::WbcOutput out_ref;
    wbc::WbcOutput<GeneratedBiped> out_gen;
    ref.tick(q, v, ref_refs, out_ref);
    gen.tick(q, v, gen_refs, out_gen);
    ASSERT_EQ(out_ref.status, wbc::WbcStatus::Ok) << k;
    ASSERT_EQ(out_gen.status, out_ref.status) << k;
    EXPECT_FALSE(out_gen.fallback);
    w.add((out_gen.tau_unclamped - out_ref.tau_unclamped).cwiseAbs().maxCoeff());
    EXPECT_GT(out_ref.tau_unclamped.cwiseAbs().maxCoeff(), 10.0);  // the robot is held against gravity
  }
  // measured 2.0e-9 N m on torques of ~100 N m (the model parameters agree to 1e-12; this
  // controller is compiled at the tests' -O1, the reference one at -O3): 10x that
  EXPECT_LE(w.value(), 2e-8);
}

}  // namespace
