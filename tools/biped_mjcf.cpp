// spwbc_biped_mjcf <out.xml>: writes the MJCF of the reference biped (models/biped.xml).
// Regenerate the committed file after any change to include/spwbc/robots/biped.hpp or to the
// writer:  cmake --build <build> --target spwbc_biped_mjcf && <build>/tools/spwbc_biped_mjcf models/biped.xml
// (the CTest `biped_mjcf_up_to_date` fails while models/biped.xml is stale).
#include <spwbc/robots/biped.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "mjcf_writer.hpp"

namespace {

using spwbc::robots::BipedTree;
using spwbc::tools::num;
using spwbc::tools::vec3;

/// Radius of the contact spheres. Each sphere's centre sits `radius` above its sole vertex (foot
/// z axis), so with the foot flat the sphere touches the floor exactly at the vertex.
constexpr double kContactRadius = 0.005;

spwbc::tools::MjcfExtras<BipedTree> bipedExtras() {
  using spwbc::Vector3;
  namespace r = spwbc::robots;
  const r::BipedGeometry geo = r::bipedGeometry();
  spwbc::tools::MjcfExtras<BipedTree> ex;
  ex.model_name = "spwbc_biped";
  ex.timestep = 0.0005;
  const std::string friction = num(geo.friction) + " 0.005 0.0001";
  // Only the floor (contype 1) and the 8 foot spheres (conaffinity 1) take part in collisions:
  // every other geom has contype = conaffinity = 0 (the <default>), and two spheres never collide.
  ex.worldbody =
      "    <light name=\"sun\" pos=\"0 0 4\" dir=\"0 0 -1\" directional=\"true\"/>\n"
      "    <geom name=\"floor\" type=\"plane\" size=\"5 5 0.1\" contype=\"1\" conaffinity=\"0\" condim=\"3\""
      " friction=\"" + friction + "\" rgba=\"0.8 0.8 0.8 1\"/>\n";
  const char* side_prefix[2] = {"l_", "r_"};
  for (int side = 0; side < 2; ++side) {
    const std::string s = side_prefix[side];
    std::string xml;
    for (int k = 0; k < 4; ++k) {
      const Vector3 c = geo.foot_vertices[k] + Vector3(0, 0, kContactRadius);
      xml += "<geom name=\"" + s + "foot_" + std::to_string(k) + "\" type=\"sphere\" size=\"" +
             num(kContactRadius) + "\" pos=\"" + vec3(c) + "\" contype=\"0\" conaffinity=\"1\" condim=\"3\" friction=\"" +
             friction + "\" rgba=\"0.9 0.3 0.3 1\"/>\n";
    }
    ex.body_xml.emplace_back(s + "ankle_roll", xml);
    // The 2RSS-1U closures: rod end (0, 0, -L) in the rod frame meets the foot. MuJoCo derives the
    // foot-side anchor from qpos0, where the ankle is assembled by construction.
    const char* rod[2] = {"rod_a", "rod_b"};
    for (int k = 0; k < 2; ++k)
      ex.equality += "    <connect name=\"" + s + "loop_" + (k == 0 ? "a" : "b") + "\" body1=\"" + s + rod[k] +
                     "\" body2=\"" + s + "ankle_roll\" anchor=\"0 0 " + num(-geo.ankle[side].rod_length[k]) + "\"/>\n";
  }
  ex.has_initial = true;
  ex.initial = r::bipedStandingConfiguration();
  ex.keyframes.emplace_back("stand", r::bipedStandingConfiguration());
  return ex;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <out.xml>\n", argv[0]);
    return 2;
  }
  std::ostringstream xml;
  std::string error;
  if (!spwbc::tools::writeMjcf(xml, spwbc::robots::makeBipedModel(), bipedExtras(), &error)) {
    std::fprintf(stderr, "spwbc_biped_mjcf: %s\n", error.c_str());
    return 1;
  }
  std::ofstream out(argv[1], std::ios::binary);
  out << xml.str();
  out.close();
  if (!out) {
    std::fprintf(stderr, "spwbc_biped_mjcf: cannot write %s\n", argv[1]);
    return 1;
  }
  return 0;
}
