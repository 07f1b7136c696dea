#pragma once
/// @file reference_mjcf.hpp
/// Pieces shared by the MJCF generators of the reference robots (biped_mjcf.cpp,
/// humanoid_mjcf.cpp): the floor, the contact spheres under the sole vertices, the loop closures
/// and the command-line entry point. Offline tool code (not installed).
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "mjcf_writer.hpp"

namespace spwbc::tools {

/// Radius of the contact spheres. Each sphere's centre sits `radius` above its sole vertex (foot
/// z axis), so with the foot flat the sphere touches the floor exactly at the vertex.
inline constexpr double kContactRadius = 0.005;

/// MuJoCo friction triple (sliding μ, torsional, rolling) of the floor and the foot spheres.
inline std::string contactFriction(double mu) { return num(mu) + " 0.005 0.0001"; }

/// The floor of a reference robot's MJCF: a light and the floor plane at the top of the world
/// body, and the plane's material in the assets (the two must go together). Only the floor
/// (contype 1) and the foot spheres (conaffinity 1) take part in collisions: every other geom has
/// contype = conaffinity = 0 (the writer's <default>), and two spheres never collide. The plane is
/// infinite for collisions (size 0 0 also draws it to the horizon), with a 0.5 m checker material
/// so that motion shows in rendered frames; its size and material do not enter the dynamics.
template <class Tree>
void addFloor(MjcfExtras<Tree>& ex, double mu) {
  ex.worldbody = "    <light name=\"sun\" pos=\"0 0 4\" dir=\"0 0 -1\" directional=\"true\"/>\n"
                 "    <geom name=\"floor\" type=\"plane\" size=\"0 0 0.1\" contype=\"1\" conaffinity=\"0\" condim=\"3\""
                 " friction=\"" + contactFriction(mu) + "\" material=\"floor_grid\"/>\n";
  ex.asset += "    <texture name=\"floor_grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.82 0.82 0.82\" rgb2=\"0.62 0.62 0.62\""
              " width=\"256\" height=\"256\"/>\n"
              "    <material name=\"floor_grid\" texture=\"floor_grid\" texrepeat=\"1 1\" texuniform=\"true\"/>\n";
}

/// Contact spheres `<prefix>foot_<k>` (k = 0 .. n-1) under the sole vertices (foot frame).
inline std::string footSpheresXml(const std::string& prefix, const Vector3* vertices, int n, double mu) {
  std::string xml;
  for (int k = 0; k < n; ++k) {
    const Vector3 c = vertices[k] + Vector3(0, 0, kContactRadius);
    xml += "<geom name=\"" + prefix + "foot_" + std::to_string(k) + "\" type=\"sphere\" size=\"" + num(kContactRadius) +
           "\" pos=\"" + vec3(c) + "\" contype=\"0\" conaffinity=\"1\" condim=\"3\" friction=\"" + contactFriction(mu) +
           "\" rgba=\"0.9 0.3 0.3 1\"/>\n";
  }
  return xml;
}

/// `main` of a generator: `<tool> <out.xml>` writes the MJCF of `model` with `ex`.
template <class Tree>
int generatorMain(int argc, char** argv, const char* tool, const Model<Tree>& model, const MjcfExtras<Tree>& ex) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <out.xml>\n", argv[0]);
    return 2;
  }
  std::ostringstream xml;
  std::string error;
  if (!writeMjcf(xml, model, ex, &error)) {
    std::fprintf(stderr, "%s: %s\n", tool, error.c_str());
    return 1;
  }
  std::ofstream out(argv[1], std::ios::binary);
  out << xml.str();
  out.close();
  if (!out) {
    std::fprintf(stderr, "%s: cannot write %s\n", tool, argv[1]);
    return 1;
  }
  return 0;
}

}  // namespace spwbc::tools
