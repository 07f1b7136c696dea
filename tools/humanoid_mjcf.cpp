// spwbc_humanoid_mjcf <out.xml>: writes the MJCF of the humanoid (models/humanoid.xml).
// Regenerate the committed file after any change to include/spwbc/robots/humanoid*.hpp or to the
// writer: cmake --build <build> --target regenerate_humanoid_mjcf
// (the CTest `humanoid_mjcf_up_to_date` fails while models/humanoid.xml is stale).
#include <spwbc/robots/humanoid_loops.hpp>

#include "reference_mjcf.hpp"

namespace {

using spwbc::robots::HumanoidTree;

bool humanoidExtras(const spwbc::robots::HumanoidModel& model, spwbc::tools::MjcfExtras<HumanoidTree>& ex,
                    std::string& error) {
  namespace r = spwbc::robots;
  namespace t = spwbc::tools;
  const r::HumanoidGeometry geo = r::humanoidGeometry();
  ex.model_name = "spwbc_humanoid";
  ex.timestep = 0.0005;
  t::addFloor(ex, geo.friction);
  for (int side = 0; side < 2; ++side) {
    const std::string s = side == 0 ? "l_" : "r_";
    ex.body_xml.emplace_back(s + "ankle_roll", t::footSpheresXml(s, geo.foot_vertices, 4, geo.friction));
    ex.body_xml.emplace_back(s + "elbow", "<site name=\"" + s + "hand\" pos=\"" + t::vec3(geo.hand[side]) + "\" size=\"0.02\"/>\n");
  }
  // The knee parallelograms (their translational rows) and the 2RSS-1U closures.
  r::HumanoidData data;
  r::HumanoidLoopData ld;
  const r::HumanoidLoopModel loops = r::makeHumanoidLoopModel(model, data, ld);
  if (!t::loopEqualities(model, loops, t::MjcfLoopStiffness{}, ex.equality, &error)) return false;
  spwbc::Vec<HumanoidTree::NQ> stand;
  const spwbc::LoopSolverResult res = r::humanoidStandingConfiguration(model, loops, data, ld, stand);
  if (!res.ok()) {
    error = std::string("standing configuration: ") + spwbc::to_string(res.status);
    return false;
  }
  ex.has_initial = true;  // qpos0: the neutral configuration (straight legs, soles on the floor)
  ex.initial = r::humanoidNeutralConfiguration();
  ex.keyframes.emplace_back("stand", stand);  // bent knees, soles flat on the floor
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const auto model = spwbc::robots::makeHumanoidModel();
  spwbc::tools::MjcfExtras<HumanoidTree> ex;
  std::string error;
  if (!humanoidExtras(model, ex, error)) {
    std::fprintf(stderr, "spwbc_humanoid_mjcf: %s\n", error.c_str());
    return 1;
  }
  return spwbc::tools::generatorMain(argc, argv, "spwbc_humanoid_mjcf", model, ex);
}
