// spwbc_biped_mjcf <out.xml>: writes the MJCF of the reference biped (models/biped.xml).
// Regenerate the committed file after any change to include/spwbc/robots/biped.hpp or to the
// writer:  cmake --build <build> --target spwbc_biped_mjcf && <build>/tools/spwbc_biped_mjcf models/biped.xml
// (the CTest `biped_mjcf_up_to_date` fails while models/biped.xml is stale).
#include <spwbc/robots/biped_loops.hpp>

#include "reference_mjcf.hpp"

namespace {

using spwbc::robots::BipedTree;

bool bipedExtras(const spwbc::robots::BipedModel& model, spwbc::tools::MjcfExtras<BipedTree>& ex, std::string& error) {
  namespace r = spwbc::robots;
  namespace t = spwbc::tools;
  const r::BipedGeometry geo = r::bipedGeometry();
  ex.model_name = "spwbc_biped";
  ex.timestep = 0.0005;
  t::addFloor(ex, geo.friction);
  for (int side = 0; side < 2; ++side)
    ex.body_xml.emplace_back(std::string(side == 0 ? "l_" : "r_") + "ankle_roll",
                             t::footSpheresXml(side == 0 ? "l_" : "r_", geo.foot_vertices, 4, geo.friction));
  // The 2RSS-1U closures: rod end (0, 0, -L) in the rod frame meets the foot.
  if (!t::loopEqualities(model, r::makeBipedLoopModel(model), t::MjcfLoopStiffness{}, ex.equality, &error)) return false;
  ex.has_initial = true;
  ex.initial = r::bipedStandingConfiguration();
  ex.keyframes.emplace_back("stand", r::bipedStandingConfiguration());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const auto model = spwbc::robots::makeBipedModel();
  spwbc::tools::MjcfExtras<BipedTree> ex;
  std::string error;
  if (!bipedExtras(model, ex, error)) {
    std::fprintf(stderr, "spwbc_biped_mjcf: %s\n", error.c_str());
    return 1;
  }
  return spwbc::tools::generatorMain(argc, argv, "spwbc_biped_mjcf", model, ex);
}
