#pragma once
/// @file mjcf_writer.hpp
/// Offline tool (not part of the installed headers): writes a MuJoCo MJCF for any spwbc::Model<Tree>.
///
/// What is written from the Model:
///   - one <body> per spwbc body, nested following Tree::parents, children in index order;
///     body pos/quat = model.jointPlacement[i] (the joint frame in the parent body frame);
///   - the joint at the body origin: hinge (axis = model.axis[i], range = position limits,
///     limited="true"), ball (unlimited) or free (only allowed on a root body whose jointPlacement
///     is the identity, because MuJoCo's free joint places the body at qpos directly);
///     zero armature, damping, stiffness and frictionloss, so MuJoCo's dynamics equal spwbc's;
///   - <inertial pos=c mass=m fullinertia=I_c> with I_c the inertia about the CoM in body axes;
///   - <motor> actuators on every Actuated hinge (ctrlrange = ±effortLimit, gear 1), named after
///     the joint;
///   - optional visual capsules from each body origin to its children (contype = conaffinity = 0,
///     so they never collide; inertiafromgeom="false", so they carry no mass).
///   - loopEqualities(): one <connect> per closure of a LoopModel (see there), with the solver
///     parameters of MjcfLoopStiffness on each, so that the MJCF alone closes the loops stiffly;
/// Robot-specific extras are passed in MjcfExtras: world-body XML (floor, lights), XML appended
/// inside named bodies (contact geometry, sites), <equality> content, keyframes, and the initial
/// pose of a free-floating root (written as the root body pos/quat, i.e. MuJoCo's qpos0).
///
/// Numbers are printed in the shortest form that parses back to the same double (std::to_chars),
/// so the MJCF carries exactly the Model's values (MuJoCo reads them with strtod).
/// MuJoCo orders: quaternions (w, x, y, z); qpos is the depth-first order of the XML joints, which
/// toMujocoQpos() reproduces; free-joint qpos = [p; quat].
#include <spwbc/algorithms/kinematics.hpp>
#include <spwbc/loops/loops.hpp>
#include <spwbc/model.hpp>

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <ostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace spwbc::tools {

/// Shortest round-trip decimal form of x ("-0" is written as "0"; fixed notation unless the
/// exponent form is much shorter, e.g. 0.0005 rather than 5e-04).
inline std::string num(double x) {
  if (x == 0.0) return "0";
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  std::string shortest(buf, r.ptr);
  const auto f = std::to_chars(buf, buf + sizeof(buf), x, std::chars_format::fixed);
  if (f.ec == std::errc() && std::size_t(f.ptr - buf) <= shortest.size() + 3) return std::string(buf, f.ptr);
  return shortest;
}
inline std::string nums(std::initializer_list<double> xs) {
  std::string s;
  for (double x : xs) {
    if (!s.empty()) s += ' ';
    s += num(x);
  }
  return s;
}
inline std::string vec3(const Vector3& v) { return nums({v.x(), v.y(), v.z()}); }
/// MuJoCo (w, x, y, z) order.
inline std::string quatWxyz(const Quaternion& q) { return nums({q.w(), q.x(), q.y(), q.z()}); }

template <class Tree>
struct MjcfExtras {
  std::string model_name = "spwbc";
  double timestep = 0.0005;
  bool visual_geoms = true;                     ///< capsules between body origins (no collision, no mass)
  double visual_radius = 0.02;
  std::string compiler_extra;                   ///< extra attributes of <compiler>
  std::string default_extra;                    ///< extra XML inside <default>
  std::string asset;                            ///< XML inside <asset>
  std::string worldbody;                        ///< XML at the top of <worldbody> (floor, lights)
  std::vector<std::pair<std::string, std::string>> body_xml;  ///< (body name, XML appended inside it; re-indented)
  std::string equality;                         ///< XML inside <equality>
  std::string contact;                          ///< XML inside <contact>
  /// Initial configuration (spwbc order): sets the root free joint's body pos/quat (MuJoCo qpos0).
  /// The other joints' qpos0 is always zero / identity (spwbc's neutral configuration).
  bool has_initial = false;
  Vec<Tree::NQ> initial = Vec<Tree::NQ>::Zero();
  std::vector<std::pair<std::string, Vec<Tree::NQ>>> keyframes;  ///< (name, q in spwbc order)
};

/// Depth-first order of the bodies as they appear in the MJCF (children in index order).
template <class Tree>
std::vector<int> mjcfBodyOrder() {
  std::vector<int> order;
  auto visit = [&](auto&& self, int parent) -> void {
    for (int i = 0; i < Tree::NB; ++i)
      if (Tree::parents[std::size_t(i)] == parent) {
        order.push_back(i);
        self(self, i);
      }
  };
  visit(visit, -1);
  return order;
}

/// q (spwbc order and conventions) -> MuJoCo qpos of the MJCF written by writeMjcf.
template <class Tree>
std::vector<double> toMujocoQpos(const Vec<Tree::NQ>& q) {
  std::vector<double> out;
  for (int i : mjcfBodyOrder<Tree>()) {
    const int iq = Tree::idx_q[std::size_t(i)];
    switch (Tree::kinds[std::size_t(i)]) {
      case JointKind::Revolute: out.push_back(q[iq]); break;
      case JointKind::Spherical: out.insert(out.end(), {q[iq + 3], q[iq], q[iq + 1], q[iq + 2]}); break;
      case JointKind::FreeFlyer:
        out.insert(out.end(), {q[iq], q[iq + 1], q[iq + 2], q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]});
        break;
      case JointKind::Fixed: break;
    }
  }
  return out;
}

/// MuJoCo solver parameters of the loop <connect>s. With MuJoCo's defaults (solref 0.02 s, solimp
/// 0.9 / 0.95) a closure is soft in absolute terms because the effective mass at it is a light
/// rod's or link's (tens of grams): 1 N·m of ankle-motor torque opens a loop by ≈ 7 mm and the
/// ankle hardly follows its motors. With these values the violation stays at a few µm under
/// ±20 N·m. timeconst must be ≥ 2 timesteps (MuJoCo's refsafe clamps it otherwise).
struct MjcfLoopStiffness {
  double timeconst = 0.001;                 ///< solref[0] [s]
  double dampratio = 1.0;                   ///< solref[1]
  double solimp[3] = {0.999, 0.9999, 0.001};  ///< d0, d_width, width [m]
};

/// <equality> content closing every loop of `lm`: one <connect name=loop body1=predecessor
/// body2=successor anchor=predecessor closure point> per closure. MuJoCo places body2's anchor
/// from qpos0 (all joints zero), so the loops must be closed at the neutral configuration; this is
/// checked (|φ| ≤ 1e-12 at q = neutral). A SphericalClosure is exactly a connect. A
/// RevoluteClosure contributes its 3 translational rows only, which is exact for a planar
/// mechanism whose hinge axes are parallel by construction (a parallelogram or four-bar: its
/// rotational rows are identically satisfied). Weld closures are not supported. Returns false with
/// `error` set if a loop has no name, is a weld, or is open at the neutral configuration.
template <class Tree, class LS>
bool loopEqualities(const Model<Tree>& model, const LoopModel<LS>& lm, const MjcfLoopStiffness& k, std::string& out,
                    std::string* error = nullptr) {
  auto fail = [&](const std::string& msg) {
    if (error) *error = msg;
    return false;
  };
  Data<Tree> data;  // tools only: a few tens of kB on the stack
  LoopData<LS> ld;
  Vec<Tree::NQ> q0;
  neutral(model, q0);
  forwardKinematics(model, data, q0);
  computeLoopResidual(model, data, lm, ld);
  const std::string attrs = " solref=\"" + nums({k.timeconst, k.dampratio}) + "\" solimp=\"" +
                            nums({k.solimp[0], k.solimp[1], k.solimp[2]}) + "\"";
  out.clear();
  for (int l = 0; l < LS::NL; ++l) {
    const auto i = std::size_t(l);
    const char* name = lm.names[i];
    if (name == nullptr || name[0] == '\0') return fail("every loop needs a name");
    if (LS::kinds[i] == ClosureKind::Weld) return fail(std::string("weld loop '") + name + "' is not supported");
    for (int r = LS::row[i]; r < LS::row[i] + LS::ncs[i]; ++r)
      if (!(std::abs(ld.phi[r]) <= 1e-12)) return fail(std::string("loop '") + name + "' is open at the neutral configuration");
    out += std::string("    <connect name=\"") + name + "\" body1=\"" + model.names[std::size_t(LS::preds[i])] +
           "\" body2=\"" + model.names[std::size_t(LS::succs[i])] + "\" anchor=\"" + vec3(lm.predPlacement[i].p) +
           "\"" + attrs + "/>\n";
  }
  return true;
}

/// Writes the MJCF. Returns false (and writes nothing useful) if the model cannot be expressed:
/// a free joint that is not on a root body with identity jointPlacement, or an actuated ball joint.
template <class Tree>
bool writeMjcf(std::ostream& os, const Model<Tree>& model, const MjcfExtras<Tree>& ex, std::string* error = nullptr) {
  auto fail = [&](const std::string& msg) {
    if (error) *error = msg;
    return false;
  };
  for (int i = 0; i < Tree::NB; ++i) {
    const auto b = std::size_t(i);
    if (Tree::kinds[b] == JointKind::FreeFlyer &&
        (Tree::parents[b] != -1 || !model.jointPlacement[b].R.isIdentity(0.0) || !model.jointPlacement[b].p.isZero(0.0)))
      return fail(std::string("free joint '") + model.names[b] + "' must be a root with identity jointPlacement");
    if (Tree::kinds[b] == JointKind::Spherical && Tree::actuations[b] == Actuation::Actuated)
      return fail(std::string("actuated ball joint '") + model.names[b] + "' is not supported");
    if (model.names[b] == nullptr || model.names[b][0] == '\0') return fail("every body needs a name");
  }

  os << "<!-- Generated by spwbc tools/mjcf_writer.hpp from the spwbc Model: do not edit by hand. -->\n";
  os << "<mujoco model=\"" << ex.model_name << "\">\n";
  os << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"" << ex.compiler_extra << "/>\n";
  os << "  <option timestep=\"" << num(ex.timestep) << "\" gravity=\"" << vec3(model.gravity) << "\"/>\n";
  os << "  <default>\n";
  os << "    <joint armature=\"0\" damping=\"0\" stiffness=\"0\" frictionloss=\"0\"/>\n";
  os << "    <geom contype=\"0\" conaffinity=\"0\"/>\n";
  os << "    <motor ctrllimited=\"true\" gear=\"1\"/>\n";
  os << ex.default_extra;
  os << "  </default>\n";
  if (!ex.asset.empty()) os << "  <asset>\n" << ex.asset << "  </asset>\n";
  os << "  <worldbody>\n" << ex.worldbody;

  auto writeBody = [&](auto&& self, int i, int depth) -> void {
    const auto b = std::size_t(i);
    const std::string ind(std::size_t(2 * depth), ' ');
    const SE3& X = model.jointPlacement[b];
    os << ind << "<body name=\"" << model.names[b] << "\"";
    if (Tree::kinds[b] == JointKind::FreeFlyer && ex.has_initial) {
      const int iq = Tree::idx_q[b];
      const Vec<Tree::NQ>& q0 = ex.initial;
      const Quaternion qr(q0[iq + 6], q0[iq + 3], q0[iq + 4], q0[iq + 5]);
      os << " pos=\"" << vec3(q0.template segment<3>(iq)) << "\"";
      if (!(qr.w() == 1.0 && qr.vec().isZero(0.0))) os << " quat=\"" << quatWxyz(qr) << "\"";
    } else {
      os << " pos=\"" << vec3(X.p) << "\"";
      if (!X.R.isIdentity(0.0)) os << " quat=\"" << quatWxyz(Quaternion(X.R)) << "\"";
    }
    os << ">\n";
    const Inertia& Y = model.inertia[b];
    const Matrix3 Ic = Y.inertiaAboutCom();
    os << ind << "  <inertial pos=\"" << vec3(Y.com()) << "\" mass=\"" << num(Y.m) << "\" fullinertia=\""
       << nums({Ic(0, 0), Ic(1, 1), Ic(2, 2), Ic(0, 1), Ic(0, 2), Ic(1, 2)}) << "\"/>\n";
    const int iq = Tree::idx_q[b];
    switch (Tree::kinds[b]) {
      case JointKind::Revolute:
        os << ind << "  <joint name=\"" << model.names[b] << "\" type=\"hinge\" pos=\"0 0 0\" axis=\""
           << vec3(model.axis[b]) << "\" limited=\"true\" range=\""
           << nums({model.lowerPositionLimit[iq], model.upperPositionLimit[iq]}) << "\"/>\n";
        break;
      case JointKind::Spherical:
        os << ind << "  <joint name=\"" << model.names[b] << "\" type=\"ball\" pos=\"0 0 0\" limited=\"false\"/>\n";
        break;
      case JointKind::FreeFlyer:
        os << ind << "  <freejoint name=\"" << model.names[b] << "\"/>\n";
        break;
      case JointKind::Fixed: break;
    }
    if (ex.visual_geoms)
      for (int c = 0; c < Tree::NB; ++c)
        if (Tree::parents[std::size_t(c)] == i) {
          const Vector3& pc = model.jointPlacement[std::size_t(c)].p;
          if (pc.norm() > 1e-3)
            os << ind << "  <geom type=\"capsule\" size=\"" << num(ex.visual_radius) << "\" fromto=\"0 0 0 "
               << vec3(pc) << "\" group=\"1\" rgba=\"0.6 0.6 0.7 1\"/>\n";
        }
    for (const auto& [name, xml] : ex.body_xml)
      if (name == model.names[b]) {  // re-indented line by line
        std::size_t start = 0;
        while (start < xml.size()) {
          std::size_t end = xml.find('\n', start);
          if (end == std::string::npos) end = xml.size();
          const std::string line = xml.substr(start, end - start);
          const std::size_t first = line.find_first_not_of(' ');
          if (first != std::string::npos) os << ind << "  " << line.substr(first) << "\n";
          start = end + 1;
        }
      }
    for (int c = 0; c < Tree::NB; ++c)
      if (Tree::parents[std::size_t(c)] == i) self(self, c, depth + 1);
    os << ind << "</body>\n";
  };
  for (int i = 0; i < Tree::NB; ++i)
    if (Tree::parents[std::size_t(i)] == -1) writeBody(writeBody, i, 2);
  os << "  </worldbody>\n";

  if (!ex.contact.empty()) os << "  <contact>\n" << ex.contact << "  </contact>\n";
  if (!ex.equality.empty()) os << "  <equality>\n" << ex.equality << "  </equality>\n";

  bool any_motor = false;
  for (int i = 0; i < Tree::NB; ++i)
    any_motor |= Tree::kinds[std::size_t(i)] == JointKind::Revolute && Tree::actuations[std::size_t(i)] == Actuation::Actuated;
  if (any_motor) {
    os << "  <actuator>\n";
    for (int i : mjcfBodyOrder<Tree>()) {
      const auto b = std::size_t(i);
      if (Tree::kinds[b] != JointKind::Revolute || Tree::actuations[b] != Actuation::Actuated) continue;
      const double e = model.effortLimit[Tree::idx_v[b]];
      os << "    <motor name=\"" << model.names[b] << "\" joint=\"" << model.names[b] << "\" ctrlrange=\""
         << nums({-e, e}) << "\"/>\n";
    }
    os << "  </actuator>\n";
  }

  if (!ex.keyframes.empty()) {
    os << "  <keyframe>\n";
    for (const auto& [name, q] : ex.keyframes) {
      os << "    <key name=\"" << name << "\" qpos=\"";
      const auto qm = toMujocoQpos<Tree>(q);
      for (std::size_t k = 0; k < qm.size(); ++k) os << (k ? " " : "") << num(qm[k]);
      os << "\"/>\n";
    }
    os << "  </keyframe>\n";
  }
  os << "</mujoco>\n";
  return true;
}

}  // namespace spwbc::tools
