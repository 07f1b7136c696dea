// spwbc_codegen: MJCF (or URDF + a loop side file) -> one self-contained, fixed-size spwbc header.
//
//   spwbc_codegen <model.xml|model.urdf> <out.hpp> [--namespace NS] [--loops FILE]
//                 [--serial j1,j2,...] [--parallel j1,j2,...]
//
// The model is parsed and compiled by MuJoCo itself (mj_loadXML, MuJoCo 2.2.2; it also reads URDF),
// so inertias, placements, defaults and <include>s mean exactly what MuJoCo makes of them. The
// tool allocates and may print; the header it writes does neither (docs/model.md, "Bring your own
// robot", documents the rules: body order, joint mapping, Serial/Parallel rule, loops, frames,
// contact polygons, MuJoCo index maps). Unsupported constructs stop the tool with a message that
// names the element and its line in the XML, and no header is written.
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Options {
  std::string input, output, ns, loops_file;
  std::set<std::string> force_serial, force_parallel;
};

// ---------------------------------------------------------------------------------------------
// Source positions: MuJoCo's compiled model has no line numbers, so errors look the element up in
// the XML text (the first `<tag ... name="NAME"` of the main file, or the first `<tag`).
struct Source {
  std::string path, text;
  int lineAt(std::size_t pos) const { return 1 + int(std::count(text.begin(), text.begin() + long(pos), '\n')); }
  int lineOf(const std::string& tag, const std::string& name = "") const {
    std::size_t pos = 0;
    const std::string open = "<" + tag;
    while ((pos = text.find(open, pos)) != std::string::npos) {
      const std::size_t after = pos + open.size();
      if (after < text.size() && (std::isspace(static_cast<unsigned char>(text[after])) || text[after] == '>' ||
                                  text[after] == '/')) {
        if (name.empty()) return lineAt(pos);
        const std::size_t end = text.find('>', pos);
        const std::string elem = text.substr(pos, end - pos);
        if (elem.find("name=\"" + name + "\"") != std::string::npos || elem.find("name='" + name + "'") != std::string::npos)
          return lineAt(pos);
      }
      pos = after;
    }
    return -1;
  }
};

[[noreturn]] void fail(const Source& src, const std::string& element, int line, const std::string& what) {
  std::fprintf(stderr, "%s:%d: error: <%s>: %s\n", src.path.c_str(), line, element.c_str(), what.c_str());
  std::exit(1);
}

std::string num(double x) {
  if (x == 0) return "0.0";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}
std::string vec3(const Vec3& v) { return "spwbc::Vector3(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")"; }
std::string mat3(const Mat3& R) {
  if (R == Mat3::Identity()) return "spwbc::Matrix3::Identity()";
  std::string s = "(spwbc::Matrix3() << ";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s += num(R(i, j)) + (i == 2 && j == 2 ? "" : ", ");
  return s + ").finished()";
}
std::string se3(const Mat3& R, const Vec3& p) { return "spwbc::SE3(" + mat3(R) + ", " + vec3(p) + ")"; }

/// A C++ identifier from a MuJoCo name (non-alphanumerics become '_', a leading digit gets '_').
std::string ident(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) s = "_" + s;
  static const std::set<std::string> reserved = {"NB", "NF", "NP", "NL", "auto", "int", "class", "struct", "default",
                                                 "delete", "new", "this", "template", "union", "float", "double"};
  if (reserved.count(s)) s += "_";
  return s;
}

Mat3 quatToMat(const double* q) {  // MuJoCo (w, x, y, z)
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}
const char* mjName(const mjModel* m, mjtObj type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n ? n : "";
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// ---------------------------------------------------------------------------------------------
struct Body {
  std::string name, id;
  int mj = -1;            // MuJoCo body id
  int parent = -1;        // spwbc parent (-1 world)
  int jnt = -1;           // MuJoCo joint id (-1: fixed)
  int type = -1;          // mjtJoint or -1
  Vec3 offset = Vec3::Zero();  // spwbc body frame origin in the MuJoCo body frame (the joint anchor)
  Mat3 R = Mat3::Identity();   // joint placement in the parent's spwbc frame
  Vec3 p = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double mass = 0;
  Vec3 com = Vec3::Zero();
  Mat3 Ic = Mat3::Zero();
  bool actuated = false, parallel = false;
  double effort = 0;
  bool limited = false;
  double lo = 0, hi = 0;
  int nq = 0, nv = 0, iq = 0, iv = 0;
};

// The spwbc joint type of a body: a hinge whose axis (in its joint frame) is exactly a coordinate
// axis becomes the axis-typed JointRevoluteX/Y/Z (cheaper kernels), any other hinge JointRevolute.
static std::string jointTypeName(const Body& b) {
  if (b.type == mjJNT_FREE) return "JointFreeFlyer";
  if (b.type == mjJNT_BALL) return "JointSpherical";
  if (b.type != mjJNT_HINGE) return "JointFixed";
  for (int k = 0; k < 3; ++k)
    if (b.axis == Vec3::Unit(k)) return std::string("JointRevolute") + "XYZ"[k];
  return "JointRevolute";
}

struct Loop {
  std::string name, kind;  // "Spherical" / "Weld"
  int eq = -1, pred = -1, succ = -1;
  Mat3 Rp = Mat3::Identity(), Rs = Mat3::Identity();
  Vec3 pp = Vec3::Zero(), ps = Vec3::Zero();
};

struct Frame {
  std::string name, id;
  int body = -1;
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
};

struct Polygon {
  std::string name, id;
  int body = -1;
  std::vector<std::pair<int, Vec3>> vertices;  // (k, point in the body frame)
};

/// The URDF loop side file (URDF has no loops): one closure per line,
///   connect <name> <body1> <body2> <ax> <ay> <az>      anchor in body1's frame
///   weld    <name> <body1> <body2> [<ax> <ay> <az>]    anchor in body2's frame (default origin)
/// '#' starts a comment. The loops must be closed at the model's reference configuration.
struct SideLoop {
  std::string kind, name, body1, body2;
  Vec3 anchor = Vec3::Zero();
  int line = 0;
};

std::vector<SideLoop> readLoopFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "%s: error: cannot read the loop file\n", path.c_str());
    std::exit(1);
  }
  std::vector<SideLoop> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::stringstream ss(line);
    SideLoop l;
    l.line = n;
    if (!(ss >> l.kind)) continue;
    if ((l.kind != "connect" && l.kind != "weld") || !(ss >> l.name >> l.body1 >> l.body2)) {
      std::fprintf(stderr, "%s:%d: error: expected 'connect|weld <name> <body1> <body2> [ax ay az]'\n", path.c_str(), n);
      std::exit(1);
    }
    double a[3];
    if (ss >> a[0] >> a[1] >> a[2]) l.anchor = Vec3(a[0], a[1], a[2]);
    else if (l.kind == "connect") {
      std::fprintf(stderr, "%s:%d: error: connect needs an anchor 'ax ay az' in body1's frame\n", path.c_str(), n);
      std::exit(1);
    }
    out.push_back(l);
  }
  return out;
}

bool parseArgs(int argc, char** argv, Options& o) {
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--namespace") o.ns = next();
    else if (a == "--loops") o.loops_file = next();
    else if (a == "--serial") for (auto& s : splitList(next())) o.force_serial.insert(s);
    else if (a == "--parallel") for (auto& s : splitList(next())) o.force_parallel.insert(s);
    else pos.push_back(a);
  }
  if (pos.size() != 2) return false;
  o.input = pos[0];
  o.output = pos[1];
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parseArgs(argc, argv, opt)) {
    std::fprintf(stderr,
                 "usage: spwbc_codegen <model.xml|model.urdf> <out.hpp> [--namespace NS] [--loops FILE]\n"
                 "                     [--serial joint,...] [--parallel joint,...]\n");
    return 2;
  }
  Source src;
  src.path = opt.input;
  {
    std::ifstream in(opt.input);
    if (!in) {
      std::fprintf(stderr, "%s: error: cannot read the model\n", opt.input.c_str());
      return 1;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    src.text = ss.str();
  }
  const bool urdf = src.text.find("<robot") != std::string::npos && src.text.find("<mujoco") == std::string::npos;

  char err[2048] = "";
  mjModel* m = mj_loadXML(opt.input.c_str(), nullptr, err, sizeof(err));
  if (!m) {
    std::fprintf(stderr, "%s: error: MuJoCo could not load the model:\n%s\n", opt.input.c_str(), err);
    return 1;
  }
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);  // at qpos0, the reference (assembly) configuration

  // --- unsupported constructs
  if (m->ntendon > 0) {
    const int t = src.lineOf("spatial") > 0 ? src.lineOf("spatial") : src.lineOf("fixed");
    fail(src, "tendon", src.lineOf("tendon") > 0 ? src.lineOf("tendon") : t,
         "tendons are not supported (spwbc models rigid bodies, joints and loop closures only)");
  }
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] == mjJNT_SLIDE)
      fail(src, "joint", src.lineOf("joint", mjName(m, mjOBJ_JOINT, j)),
           std::string("joint '") + mjName(m, mjOBJ_JOINT, j) + "': slide (prismatic) joints are not supported");

  // --- bodies (spwbc body i = MuJoCo body i + 1: MuJoCo's depth-first order is topological)
  const int NB = m->nbody - 1;
  if (NB <= 0) fail(src, "worldbody", src.lineOf("worldbody"), "the model has no bodies");
  std::vector<Body> B(static_cast<std::size_t>(NB));
  for (int i = 0; i < NB; ++i) {
    Body& b = B[std::size_t(i)];
    b.mj = i + 1;
    b.name = mjName(m, mjOBJ_BODY, b.mj);
    if (b.name.empty()) b.name = "body" + std::to_string(i);
    b.parent = m->body_parentid[b.mj] - 1;
    const int nj = m->body_jntnum[b.mj];
    if (nj > 1)
      fail(src, "body", src.lineOf("body", b.name),
           "body '" + b.name + "' has " + std::to_string(nj) +
               " joints; spwbc has one joint per body: split it into a chain of bodies (massless ones are fine)");
    if (nj == 1) {
      b.jnt = m->body_jntadr[b.mj];
      b.type = m->jnt_type[b.jnt];
      if (b.type == mjJNT_FREE && b.parent != -1)
        fail(src, "joint", src.lineOf("freejoint") > 0 ? src.lineOf("freejoint") : src.lineOf("joint", mjName(m, mjOBJ_JOINT, b.jnt)),
             "free joint of body '" + b.name + "' is not at the root: only the first body may float");
      if (b.type == mjJNT_FREE && i != 0)
        fail(src, "body", src.lineOf("body", b.name), "free body '" + b.name + "' is not the first body: one floating base only");
      if (b.type != mjJNT_FREE) b.offset = Vec3(m->jnt_pos + 3 * b.jnt);
      b.axis = Vec3(m->jnt_axis + 3 * b.jnt).normalized();
      b.limited = m->jnt_limited[b.jnt] && b.type == mjJNT_HINGE;
      b.lo = m->jnt_range[2 * b.jnt];
      b.hi = m->jnt_range[2 * b.jnt + 1];
    }
    b.nq = b.type == mjJNT_FREE ? 7 : b.type == mjJNT_BALL ? 4 : b.type == mjJNT_HINGE ? 1 : 0;
    b.nv = b.type == mjJNT_FREE ? 6 : b.type == mjJNT_BALL ? 3 : b.type == mjJNT_HINGE ? 1 : 0;
    const Vec3 parentOffset = b.parent >= 0 ? B[std::size_t(b.parent)].offset : Vec3::Zero();
    if (b.type == mjJNT_FREE) {
      b.R.setIdentity();
      b.p.setZero();
    } else {
      b.R = quatToMat(m->body_quat + 4 * b.mj);
      b.p = Vec3(m->body_pos + 3 * b.mj) - parentOffset + b.R * b.offset;
    }
    b.mass = m->body_mass[b.mj];
    b.com = Vec3(m->body_ipos + 3 * b.mj) - b.offset;
    const Mat3 Ri = quatToMat(m->body_iquat + 4 * b.mj);
    b.Ic = Ri * Vec3(m->body_inertia + 3 * b.mj).asDiagonal() * Ri.transpose();
    b.Ic = 0.5 * (b.Ic + b.Ic.transpose()).eval();
  }
  // spwbc body names must be unique C++ identifiers
  {
    std::set<std::string> used;
    for (auto& b : B) {
      b.id = ident(b.name);
      while (used.count(b.id)) b.id += "_";
      used.insert(b.id);
    }
  }
  int nq = 0, nv = 0;
  for (auto& b : B) {
    b.iq = nq;
    b.iv = nv;
    nq += b.nq;
    nv += b.nv;
  }
  auto bodyOfMj = [&](int mjBody) { return mjBody - 1; };

  // --- actuators: joint transmissions only; effort limit = |gear| · force bound
  for (int a = 0; a < m->nu; ++a) {
    const std::string an = mjName(m, mjOBJ_ACTUATOR, a);
    const int line = std::max(src.lineOf("motor", an), std::max(src.lineOf("general", an), std::max(src.lineOf("position", an), src.lineOf("velocity", an))));
    if (m->actuator_trntype[a] != mjTRN_JOINT)
      fail(src, "actuator", line > 0 ? line : src.lineOf("actuator"),
           "actuator '" + an + "': only joint transmissions are supported (no tendon, site or slider-crank)");
    const int j = m->actuator_trnid[2 * a];
    const int body = bodyOfMj(m->jnt_bodyid[j]);
    Body& b = B[std::size_t(body)];
    if (b.type != mjJNT_HINGE)
      fail(src, "actuator", line > 0 ? line : src.lineOf("actuator"),
           "actuator '" + an + "' drives a " + (b.type == mjJNT_BALL ? "ball" : "free") + " joint: only hinges are actuated");
    const double gear = std::abs(m->actuator_gear[6 * a]);
    double force = mjMAXVAL;
    if (m->actuator_forcelimited[a])
      force = std::max(std::abs(m->actuator_forcerange[2 * a]), std::abs(m->actuator_forcerange[2 * a + 1]));
    const bool motorLike = m->actuator_gaintype[a] == mjGAIN_FIXED && m->actuator_biastype[a] == mjBIAS_NONE;
    if (m->actuator_ctrllimited[a] && motorLike) {
      const double c = std::max(std::abs(m->actuator_ctrlrange[2 * a]), std::abs(m->actuator_ctrlrange[2 * a + 1]));
      force = std::min(force, std::abs(m->actuator_gainprm[mjNGAIN * a]) * c);
    }
    b.actuated = true;
    b.effort += gear * force >= 1e10 ? 1e10 : gear * force;
  }

  // --- URDF has no <actuator>: a joint is actuated iff its <limit effort="E"> has E > 0 (the effort
  // limit); its <limit velocity="V"> is the velocity limit. (MuJoCo's importer drops both.)
  std::vector<double> velocityLimit(static_cast<std::size_t>(NB), 0.0);
  if (urdf) {
    for (auto& b : B) {
      if (b.type != mjJNT_HINGE) continue;
      const std::string jn = mjName(m, mjOBJ_JOINT, b.jnt);
      std::size_t pos = 0;
      while ((pos = src.text.find("<joint", pos)) != std::string::npos) {
        const std::size_t end = src.text.find("</joint>", pos);
        const std::string elem = src.text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        pos += 6;
        if (elem.find("name=\"" + jn + "\"") == std::string::npos) continue;
        auto attr = [&](const char* a) {
          const std::size_t l = elem.find("<limit");
          if (l == std::string::npos) return 0.0;
          const std::size_t k = elem.find(std::string(a) + "=\"", l);
          return k == std::string::npos ? 0.0 : std::atof(elem.c_str() + k + std::strlen(a) + 2);
        };
        if (attr("effort") > 0) {
          b.actuated = true;
          b.effort = attr("effort");
        }
        velocityLimit[static_cast<std::size_t>(&b - B.data())] = attr("velocity");
        break;
      }
    }
  }

  // --- loops: <equality> connect -> SphericalClosure (3 rows), weld -> WeldClosure (6 rows)
  std::vector<Loop> loops;
  auto worldFrame = [&](int mjBody, const Vec3& pointMjBody, Mat3& R, Vec3& p) {
    R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * mjBody);
    p = Vec3(d->xpos + 3 * mjBody) + R * pointMjBody;
  };
  // fromMj: the equality's eq_data, completed by MuJoCo's mj_setConst at qpos0, gives both sides;
  // else (loop side file) the side that has no anchor is placed where the other sits at qpos0.
  auto addLoop = [&](const std::string& kind, const std::string& name, int b1, int b2, const Vec3& anchor,
                     const std::string& element, int line, const double* fromMj) {
    if (b1 <= 0 || b2 <= 0)
      fail(src, element, line, "loop '" + name + "' is attached to the world: close it on a (fixed) body instead");
    if (b1 == b2) fail(src, element, line, "loop '" + name + "' joins a body to itself");
    Loop l;
    l.name = name.empty() ? "loop" + std::to_string(loops.size()) : name;
    l.kind = kind;
    l.pred = bodyOfMj(b1);
    l.succ = bodyOfMj(b2);
    const Body& P = B[std::size_t(l.pred)];
    const Body& S = B[std::size_t(l.succ)];
    Mat3 R1, R2;
    Vec3 x1, x2;
    if (kind == "Spherical") {
      // anchor on body1 (its MuJoCo frame); body2's point is where the anchor sits at qpos0
      // (what MuJoCo's mj_setConst stores in eq_data[3:6]).
      worldFrame(b1, anchor, R1, x1);
      worldFrame(b2, Vec3::Zero(), R2, x2);
      l.pp = anchor - P.offset;
      l.ps = (fromMj ? Vec3(fromMj + 3) : Vec3(R2.transpose() * (x1 - x2))) - S.offset;
    } else {
      // anchor on body2; body1's frame is body2's anchor frame at qpos0 (eq_data relpose).
      worldFrame(b2, anchor, R2, x2);
      worldFrame(b1, Vec3::Zero(), R1, x1);
      l.ps = anchor - S.offset;
      l.Rp = fromMj ? quatToMat(fromMj + 6) : Mat3(R1.transpose() * R2);
      l.pp = (fromMj ? Vec3(fromMj + 3) : Vec3(R1.transpose() * (x2 - x1))) - P.offset;
      // the loop must be closed at qpos0 (MuJoCo's relpose and our assembly agree)
      if (fromMj && ((R1.transpose() * (x2 - x1) - Vec3(fromMj + 3)).norm() > 1e-6 ||
                     !(R1.transpose() * R2).isApprox(quatToMat(fromMj + 6), 1e-6)))
        fail(src, element, line, "weld '" + name + "' is not closed at the reference configuration qpos0");
    }
    loops.push_back(l);
  };
  for (int e = 0; e < m->neq; ++e) {
    const std::string en = mjName(m, mjOBJ_EQUALITY, e);
    const double* data = m->eq_data + mjNEQDATA * e;
    const int type = m->eq_type[e];
    if (type == mjEQ_CONNECT) {
      const int line = src.lineOf("connect", en);
      addLoop("Spherical", en, m->eq_obj1id[e], m->eq_obj2id[e], Vec3(data[0], data[1], data[2]), "connect", line, data);
      loops.back().eq = e;
    } else if (type == mjEQ_WELD) {
      const int line = src.lineOf("weld", en);
      addLoop("Weld", en, m->eq_obj1id[e], m->eq_obj2id[e], Vec3(data[0], data[1], data[2]), "weld", line, data);
      loops.back().eq = e;
    } else {
      const char* tag = type == mjEQ_JOINT ? "joint" : type == mjEQ_TENDON ? "tendon" : "distance";
      const int line = std::max(src.lineOf(std::string(tag), en), src.lineOf("equality"));
      fail(src, tag, line,
           "equality '" + en + "': only <connect> (spherical closure) and <weld> (rigid closure) are supported");
    }
  }
  if (!opt.loops_file.empty()) {
    for (const SideLoop& sl : readLoopFile(opt.loops_file)) {
      const int b1 = mj_name2id(m, mjOBJ_BODY, sl.body1.c_str()), b2 = mj_name2id(m, mjOBJ_BODY, sl.body2.c_str());
      if (b1 < 0 || b2 < 0) {
        std::fprintf(stderr, "%s:%d: error: unknown body '%s'\n", opt.loops_file.c_str(), sl.line,
                     (b1 < 0 ? sl.body1 : sl.body2).c_str());
        return 1;
      }
      addLoop(sl.kind == "connect" ? "Spherical" : "Weld", sl.name, b1, b2, sl.anchor, "loop file", sl.line, nullptr);
    }
  } else if (urdf) {
    std::fprintf(stderr, "%s: note: URDF without --loops: the model has no loops\n", opt.input.c_str());
  }

  // --- Serial / Parallel: a DoF is Parallel iff it moves the predecessor side (body1) of some loop
  // and is not on the path from the root to that loop's successor (body2); overrides by name.
  auto supports = [&](int j, int i) {
    while (i >= 0) {
      if (i == j) return true;
      i = B[std::size_t(i)].parent;
    }
    return false;
  };
  for (int i = 0; i < NB; ++i) {
    Body& b = B[std::size_t(i)];
    if (b.type == mjJNT_FREE || b.nv == 0) continue;
    for (const Loop& l : loops)
      if (supports(i, l.pred) && !supports(i, l.succ)) b.parallel = true;
    const std::string jn = mjName(m, mjOBJ_JOINT, b.jnt);
    if (opt.force_serial.count(jn)) b.parallel = false;
    if (opt.force_parallel.count(jn)) b.parallel = true;
  }
  for (const auto& set : {opt.force_serial, opt.force_parallel})
    for (const std::string& jn : set)
      if (mj_name2id(m, mjOBJ_JOINT, jn.c_str()) < 0) {
        std::fprintf(stderr, "error: --serial/--parallel names unknown joint '%s'\n", jn.c_str());
        return 1;
      }

  // --- frames from <site>s; contact polygons from sites / sphere geoms named <polygon>_<k>
  // where <polygon> ends in "foot" or "sole".
  std::vector<Frame> frames;
  std::map<std::string, Polygon> polys;
  auto polygonName = [](const std::string& n, std::string& poly, int& k) {
    const auto u = n.rfind('_');
    if (u == std::string::npos || u + 1 >= n.size()) return false;
    for (std::size_t c = u + 1; c < n.size(); ++c)
      if (!std::isdigit(static_cast<unsigned char>(n[c]))) return false;
    poly = n.substr(0, u);
    k = std::stoi(n.substr(u + 1));
    auto endsWith = [&](const char* s) {
      const std::size_t L = std::strlen(s);
      return poly.size() >= L && poly.compare(poly.size() - L, L, s) == 0;
    };
    return endsWith("foot") || endsWith("sole");
  };
  auto addVertex = [&](const std::string& n, int mjBody, const Vec3& pMj, const char* tag) {
    std::string poly;
    int k = 0;
    if (!polygonName(n, poly, k) || mjBody <= 0) return;
    Polygon& P = polys[poly];
    const int body = bodyOfMj(mjBody);
    if (P.body >= 0 && P.body != body)
      fail(src, tag, src.lineOf(tag, n), "contact polygon '" + poly + "' has vertices on two bodies");
    P.name = poly;
    P.body = body;
    P.vertices.emplace_back(k, pMj - B[std::size_t(body)].offset);
  };
  for (int s = 0; s < m->nsite; ++s) {
    const std::string n = mjName(m, mjOBJ_SITE, s);
    const int mb = m->site_bodyid[s];
    if (n.empty() || mb <= 0) continue;
    Frame f;
    f.name = n;
    f.body = bodyOfMj(mb);
    f.R = quatToMat(m->site_quat + 4 * s);
    f.p = Vec3(m->site_pos + 3 * s) - B[std::size_t(f.body)].offset;
    frames.push_back(f);
    addVertex(n, mb, Vec3(m->site_pos + 3 * s), "site");
  }
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string n = mjName(m, mjOBJ_GEOM, g);
    if (n.empty() || m->geom_type[g] != mjGEOM_SPHERE) continue;
    // a contact sphere's vertex is its lowest point along the body's -z (centre - radius z)
    addVertex(n, m->geom_bodyid[g], Vec3(m->geom_pos + 3 * g) - m->geom_size[3 * g] * Vec3::UnitZ(), "geom");
  }
  {
    std::set<std::string> used;
    for (auto& f : frames) {
      f.id = ident(f.name);
      while (used.count(f.id)) f.id += "_";
      used.insert(f.id);
    }
    used.clear();
    for (auto& [k, P] : polys) {
      std::sort(P.vertices.begin(), P.vertices.end(), [](auto& a, auto& b) { return a.first < b.first; });
      P.id = ident(P.name);
      while (used.count(P.id)) P.id += "_";
      used.insert(P.id);
    }
  }
  std::size_t maxVerts = 0;
  for (auto& [k, P] : polys) maxVerts = std::max(maxVerts, P.vertices.size());

  // --- mechanism templates: named in the comments; a 2RSS-1U ankle in the template's body layout,
  // pitch about y and roll about x also gets its Ankle2RSS1UGeometry (for the closed-form IK). The
  // generic closures are used either way.
  std::vector<std::string> templates;
  std::vector<std::string> ankleGeometry;  // emitted functions, one per closed-form ankle
  auto isHinge = [&](int i) { return i >= 0 && B[std::size_t(i)].type == mjJNT_HINGE; };
  for (std::size_t a = 0; a < loops.size(); ++a)
    for (std::size_t c = a + 1; c < loops.size(); ++c) {
      const Loop &la = loops[a], &lc = loops[c];
      if (la.kind != "Spherical" || lc.kind != "Spherical" || la.succ != lc.succ) continue;
      const int roll = la.succ, pitch = B[std::size_t(roll)].parent;
      const int shank = pitch >= 0 ? B[std::size_t(pitch)].parent : -1;
      const int ra = la.pred, rc = lc.pred;
      const int ma = B[std::size_t(ra)].parent, mc = B[std::size_t(rc)].parent;
      if (!isHinge(roll) || !isHinge(pitch) || shank < 0 || B[std::size_t(ra)].type != mjJNT_BALL ||
          B[std::size_t(rc)].type != mjJNT_BALL || !isHinge(ma) || !isHinge(mc) || B[std::size_t(ma)].parent != shank ||
          B[std::size_t(mc)].parent != shank || !B[std::size_t(ma)].actuated || !B[std::size_t(mc)].actuated)
        continue;
      // the template's layout, with one joint type for both motors (its CrankJoint); the template
      // places each motor unrotated in the shank with the shank-frame axis of the geometry below,
      // so an axis-typed motor (its axis a coordinate axis of its own frame) fits only if its body
      // is not rotated against the shank
      const std::string crankType = jointTypeName(B[std::size_t(ma)]);
      const bool crankFits = crankType == "JointRevolute" ||
                             (B[std::size_t(ma)].R.isApprox(Mat3::Identity(), 1e-12) &&
                              B[std::size_t(mc)].R.isApprox(Mat3::Identity(), 1e-12));
      const bool layout = pitch + 1 == roll && ma == pitch + 2 && ra == pitch + 3 && mc == pitch + 4 && rc == pitch + 5 &&
                          crankType == jointTypeName(B[std::size_t(mc)]) && crankFits;
      std::string t = "2RSS-1U ankle (loops/ankle_2rss1u.hpp): shank " + B[std::size_t(shank)].id + ", U-joint " +
                      B[std::size_t(pitch)].id + " -> " + B[std::size_t(roll)].id + ", cranks " + B[std::size_t(ma)].id +
                      " / " + B[std::size_t(mc)].id + ", rods " + B[std::size_t(ra)].id + " / " + B[std::size_t(rc)].id +
                      ", loops " + la.name + " / " + lc.name + ".";
      const Body &bp = B[std::size_t(pitch)], &br = B[std::size_t(roll)];
      // the template's U-joint: the cross at the pitch joint, the foot (roll) frame at its centre,
      // neither rotated against its parent (the axes themselves may point anywhere)
      const bool axes = bp.R.isApprox(Mat3::Identity(), 1e-12) && br.R.isApprox(Mat3::Identity(), 1e-12) &&
                        br.p.norm() < 1e-12;
      const std::string k = std::to_string(ankleGeometry.size());
      if (layout && axes) {
        t += " Body layout = Ankle2RSS1U<" + std::to_string(shank) + ", " + std::to_string(pitch) +
             ">::Links: Ankle" + k + " and ankleGeometry" + k +
             "() below give its closed-form IK (spwbc::Ankle2RSS1UClosedForm).";
        std::ostringstream g;
        g << "/// 2RSS-1U ankle " << k << " (" << bp.id << " ... " << B[std::size_t(rc)].id
          << "): the template whose links these bodies are, and its geometry\n"
          << "/// (shank frame; assembled at q = 0), for spwbc::Ankle2RSS1UClosedForm(ankleGeometry" << k
          << "()): its motorAngles(pitch, roll) are\n/// the q of " << B[std::size_t(ma)].id << " / "
          << B[std::size_t(mc)].id << " that close the loops at those q of " << bp.id << " / " << br.id << ".\n";
        g << "using Ankle" << k << " = spwbc::Ankle2RSS1U<" << shank << ", " << pitch << ", spwbc::"
          << jointTypeName(bp) << ", spwbc::" << jointTypeName(br) << ", spwbc::" << crankType << ">;\n";
        g << "static_assert(spwbc::linksPlacedAt<Tree, " << pitch << ", Ankle" << k << "::Links>());\n";
        g << "inline spwbc::Ankle2RSS1UGeometry ankleGeometry" << k << "() {\n  spwbc::Ankle2RSS1UGeometry g;\n";
        g << "  g.ujoint = " << vec3(bp.p) << ";\n";
        g << "  g.pitch_axis = " << vec3(bp.axis.normalized()) << ";\n";
        g << "  g.roll_axis = " << vec3(br.axis.normalized()) << ";\n";
        const int motors[2] = {ma, mc}, rods[2] = {ra, rc};
        const Loop* ls[2] = {&la, &lc};
        for (int i = 0; i < 2; ++i) {
          const Body &bm = B[std::size_t(motors[i])], &bo = B[std::size_t(rods[i])];
          // crank tip at angle 0 = the rod's joint centre; its circle's centre on the motor axis
          const Vec3 axis = (bm.R * bm.axis).normalized();
          const Vec3 d = bm.R * bo.p;
          const Vec3 radial = d - d.dot(axis) * axis;
          g << "  g.crank_pivot[" << i << "] = " << vec3(bm.p + d.dot(axis) * axis) << ";\n";
          g << "  g.crank_axis[" << i << "] = " << vec3(axis) << ";\n";
          g << "  g.crank_zero_dir[" << i << "] = " << vec3(radial.normalized()) << ";\n";
          g << "  g.crank_length[" << i << "] = " << num(radial.norm()) << ";\n";
          g << "  g.rod_length[" << i << "] = " << num(ls[i]->pp.norm()) << ";\n";
          g << "  g.foot_attach[" << i << "] = " << vec3(ls[i]->ps) << ";\n";
          if (bm.limited)
            g << "  g.motor_limits[" << i << "][0] = " << num(bm.lo) << ";\n  g.motor_limits[" << i
              << "][1] = " << num(bm.hi) << ";\n";
          if (bm.actuated) g << "  g.motor_effort[" << i << "] = " << num(bm.effort) << ";\n";
        }
        if (bp.limited) g << "  g.pitch_limits[0] = " << num(bp.lo) << ";\n  g.pitch_limits[1] = " << num(bp.hi) << ";\n";
        if (br.limited) g << "  g.roll_limits[0] = " << num(br.lo) << ";\n  g.roll_limits[1] = " << num(br.hi) << ";\n";
        g << "  return g;\n}\n\n";
        ankleGeometry.push_back(g.str());
      } else {
        t += layout ? " Body layout = Ankle2RSS1U<" + std::to_string(shank) + ", " + std::to_string(pitch) +
                          ">::Links, but the U-joint's frames are rotated or offset: generic closures only."
                    : " Body order (or the motors' joint types or frames) differs from Ankle2RSS1U<Shank, First>::Links: generic closures only.";
      }
      templates.push_back(t);
    }
  for (const Loop& l : loops) {
    if (l.kind != "Spherical") continue;
    const int coupler = l.pred, knee = l.succ;
    if (!isHinge(coupler) || !isHinge(knee)) continue;
    const int motor = B[std::size_t(coupler)].parent;
    if (!isHinge(motor) || B[std::size_t(motor)].parent != B[std::size_t(knee)].parent) continue;
    const Vec3 ax = B[std::size_t(knee)].axis;
    bool parallelAxes = true;
    for (int i : {motor, coupler, knee}) parallelAxes = parallelAxes && B[std::size_t(i)].axis.cross(ax).norm() < 1e-9;
    for (int i : {motor, coupler, knee}) parallelAxes = parallelAxes && B[std::size_t(i)].R.isApprox(Mat3::Identity());
    if (!parallelAxes) continue;
    // Four-bar M (motor pivot) - C (coupler pivot) - S (closure) - K (knee pivot), in the parent frame.
    const Vec3 M = B[std::size_t(motor)].p, K = B[std::size_t(knee)].p;
    const Vec3 C = M + B[std::size_t(coupler)].p;
    const Vec3 S = K + l.ps;
    const bool parallelogram = ((C - M) - (S - K)).norm() < 1e-9 && ((S - C) - (K - M)).norm() < 1e-9;
    // Instantaneous transmission at qpos0 (rigid coupler: (v_C - v_S) . (C - S) = 0, both pivots
    // turning about ax relative to the parent): crank rate / knee rate.
    const Vec3 cs = C - S;
    const double crankArm = ax.cross(C - M).dot(cs), kneeArm = ax.cross(S - K).dot(cs);
    std::ostringstream transmission;
    transmission.precision(4);
    if (parallelogram)
      transmission << "; unit transmission (knee angle = crank angle).";
    else if (std::abs(crankArm) > 1e-12)
      transmission << "; transmission (crank rate / " << B[std::size_t(knee)].id << " rate) " << kneeArm / crankArm
                   << " at qpos0, configuration-dependent: generic closures (RD, FD and DMC take it as is).";
    else
      transmission << "; at a toggle (singular) position at qpos0.";
    templates.push_back(std::string(parallelogram ? "parallelogram knee (loops/parallelogram_knee.hpp)" : "planar four-bar") +
                        ": " + B[std::size_t(motor)].id + " -> " + B[std::size_t(coupler)].id + " closes on " +
                        B[std::size_t(knee)].id + " (loop " + l.name + ")" + transmission.str());
  }

  // --- write the header
  std::string ns = opt.ns.empty() ? ident(m->names) : opt.ns;
  std::ostringstream o;
  std::string inputName = opt.input.substr(opt.input.find_last_of('/') == std::string::npos ? 0 : opt.input.find_last_of('/') + 1);
  o << "#pragma once\n";
  o << "/// @file " << opt.output.substr(opt.output.find_last_of('/') + 1) << "\n";
  o << "/// Generated by spwbc_codegen from " << inputName << " (MuJoCo model \"" << m->names << "\"). Do not edit: it\n";
  o << "/// is regenerated by spwbc_generate_model() when the model changes (docs/model.md).\n";
  o << "///\n/// " << NB << " bodies, nq = " << nq << ", nv = " << nv << ", " << loops.size() << " loops.\n";
  for (const auto& t : templates) o << "/// Recognised mechanism: " << t << "\n";
  o << "/// Body i is MuJoCo body i + 1; each body frame sits at its joint's anchor (MuJoCo's body frame\n";
  o << "/// translated by the joint pos). Loops are assembled at MuJoCo's qpos0 (referenceConfiguration()).\n";
  o << "#include <array>\n\n#include \"spwbc/loops/loops.hpp\"\n#include \"spwbc/model/configuration.hpp\"\n";
  o << "#include \"spwbc/model/data.hpp\"\n\nnamespace " << ns << " {\n\n";
  o << "// clang-format off\nusing Tree = spwbc::Tree<\n";
  for (int i = 0; i < NB; ++i) {
    const Body& b = B[std::size_t(i)];
    const std::string jt = jointTypeName(b);
    const char* act = b.type == mjJNT_FREE || b.nv == 0 ? "Unactuated" : b.actuated ? "Actuated" : "Passive";
    o << "    spwbc::Link<spwbc::" << jt << ", " << b.parent << ", spwbc::Actuation::" << act << ", spwbc::Mechanism::"
      << (b.parallel ? "Parallel" : "Serial") << ">" << (i + 1 < NB ? "," : ">;") << "  // " << i << " " << b.name << "\n";
  }
  o << "using Loops = spwbc::LoopSet<Tree";
  for (const Loop& l : loops) o << ",\n    spwbc::" << l.kind << "Closure<" << l.pred << ", " << l.succ << ">  /* " << l.name << " */";
  o << ">;\n// clang-format on\n";
  o << "using Model = spwbc::Model<Tree>;\nusing Data = spwbc::Data<Tree>;\n";
  o << "using LoopModel = spwbc::LoopModel<Loops>;\nusing LoopData = spwbc::LoopData<Loops>;\n\n";
  o << "static_assert(Tree::NB == " << NB << " && Tree::NQ == " << nq << " && Tree::NV == " << nv << ");\n\n";

  o << "/// Body indices.\nstruct Bodies {\n";
  for (int i = 0; i < NB; ++i) o << "  static constexpr int " << B[std::size_t(i)].id << " = " << i << ";\n";
  o << "};\n\ninline constexpr std::array<const char*, Tree::NB> kBodyNames{\n";
  for (int i = 0; i < NB; ++i) o << "    \"" << B[std::size_t(i)].name << "\"" << (i + 1 < NB ? ",\n" : "};\n");
  o << "inline constexpr std::array<const char*, Loops::NL> kLoopNames{";
  for (std::size_t l = 0; l < loops.size(); ++l) o << (l ? ", " : "") << "\"" << loops[l].name << "\"";
  o << "};\n\n";

  // MuJoCo index maps
  std::vector<int> qmap(static_cast<std::size_t>(nq)), vmap(static_cast<std::size_t>(nv));
  for (const Body& b : B) {
    if (b.nv == 0) continue;
    const int qa = m->jnt_qposadr[b.jnt], da = m->jnt_dofadr[b.jnt];
    if (b.type == mjJNT_FREE) {
      for (int k = 0; k < 3; ++k) qmap[std::size_t(b.iq + k)] = qa + k;
      for (int k = 0; k < 3; ++k) qmap[std::size_t(b.iq + 3 + k)] = qa + 4 + k;
      qmap[std::size_t(b.iq + 6)] = qa + 3;
      for (int k = 0; k < 3; ++k) vmap[std::size_t(b.iv + k)] = da + 3 + k;       // ω (body) ↔ qvel[3:6]
      for (int k = 0; k < 3; ++k) vmap[std::size_t(b.iv + 3 + k)] = da + k;       // v_b ↔ qvel[0:3] = R v_b
    } else if (b.type == mjJNT_BALL) {
      for (int k = 0; k < 3; ++k) qmap[std::size_t(b.iq + k)] = qa + 1 + k;
      qmap[std::size_t(b.iq + 3)] = qa;
      for (int k = 0; k < 3; ++k) vmap[std::size_t(b.iv + k)] = da + k;
    } else {
      qmap[std::size_t(b.iq)] = qa;
      vmap[std::size_t(b.iv)] = da;
    }
  }
  auto intArray = [&](const std::vector<int>& v) {
    std::string s = "{";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + "}";
  };
  std::vector<int> mjBody, mjJoint, mjEq;
  for (const Body& b : B) { mjBody.push_back(b.mj); mjJoint.push_back(b.jnt); }
  for (const Loop& l : loops) mjEq.push_back(l.eq);
  o << "/// Index maps to the MuJoCo model this header was generated from (mjModel of the same file).\n";
  o << "///   qpos[i]: MuJoCo qpos index of spwbc q index i (quaternions reordered: ours (x, y, z, w),\n";
  o << "///            MuJoCo's (w, x, y, z)); a plain permutation.\n";
  o << "///   dof[k]:  MuJoCo qvel index of spwbc v index k. A permutation, except that the free-flyer's\n";
  o << "///            linear rows also rotate: qvel[dof[3..5]] = R · v[3..5] (MuJoCo: world ṗ; ours: body).\n";
  o << "///   body[i], joint[i] (-1: fixed), equality[l] (-1: from the loop side file).\n";
  o << "struct MujocoIndex {\n";
  o << "  static constexpr int nq = " << m->nq << ", nv = " << m->nv << ", nbody = " << m->nbody << ";\n";
  o << "  static constexpr bool has_free_flyer = " << (B[0].type == mjJNT_FREE ? "true" : "false") << ";\n";
  o << "  static constexpr std::array<int, Tree::NQ> qpos" << intArray(qmap) << ";\n";
  o << "  static constexpr std::array<int, Tree::NV> dof" << intArray(vmap) << ";\n";
  o << "  static constexpr std::array<int, Tree::NB> body" << intArray(mjBody) << ";\n";
  o << "  static constexpr std::array<int, Tree::NB> joint" << intArray(mjJoint) << ";\n";
  o << "  static constexpr std::array<int, Loops::NL> equality" << intArray(mjEq) << ";\n";
  o << "};\n\n";

  // makeModel
  o << "/// Placements, axes, inertias (about each body's origin, from MuJoCo's compiled inertials), limits\n";
  o << "/// (hinge ranges; effort = |gear| x force bound of the joint's actuators), names, gravity.\n";
  o << "/// MJCF has no velocity limits: velocityLimit stays at Model's default (1e10) (URDF: <limit velocity>).\n";
  o << "inline Model makeModel() {\n  Model m;\n";
  o << "  for (int i = 0; i < Tree::NB; ++i) m.names[std::size_t(i)] = kBodyNames[std::size_t(i)];\n";
  o << "  m.gravity = " << vec3(Vec3(m->opt.gravity)) << ";\n";
  for (int i = 0; i < NB; ++i) {
    const Body& b = B[std::size_t(i)];
    o << "  // " << i << " " << b.name << "\n";
    if (!(b.R == Mat3::Identity() && b.p.isZero(0)))
      o << "  m.jointPlacement[" << i << "] = " << se3(b.R, b.p) << ";\n";
    if (b.type == mjJNT_HINGE) o << "  m.axis[" << i << "] = " << vec3(b.axis) << ";\n";
    o << "  m.inertia[" << i << "] = spwbc::Inertia::FromMassComInertia(" << num(b.mass) << ", " << vec3(b.com) << ", "
      << mat3(b.Ic) << ");\n";
    if (b.limited) {
      o << "  m.lowerPositionLimit[" << b.iq << "] = " << num(b.lo) << ";\n";
      o << "  m.upperPositionLimit[" << b.iq << "] = " << num(b.hi) << ";\n";
    }
    if (b.actuated) o << "  m.effortLimit[" << b.iv << "] = " << num(b.effort) << ";\n";
    if (velocityLimit[std::size_t(i)] > 0) o << "  m.velocityLimit[" << b.iv << "] = " << num(velocityLimit[std::size_t(i)]) << ";\n";
  }
  o << "  return m;\n}\n\n";

  // reference configuration
  o << "/// MuJoCo's qpos0 in spwbc's layout: the configuration at which the loops were assembled.\n";
  o << "inline spwbc::Vec<Tree::NQ> referenceConfiguration() {\n  spwbc::Vec<Tree::NQ> q;\n";
  if (nq > 0) {
    o << "  q << ";
    for (int i = 0; i < nq; ++i) o << num(m->qpos0[qmap[std::size_t(i)]]) << (i + 1 < nq ? ", " : ";\n");
  }
  o << "  return q;\n}\n\n";

  // loop model
  o << "/// Closure frames (predecessor = MJCF body1, successor = body2; rows φ = p_succ - p_pred, world\n";
  o << "/// axes: docs/conventions.md gives the sign against MuJoCo's efc_J) and structural ranks\n";
  o << "/// measured at referenceConfiguration().\n";
  o << "inline LoopModel makeLoopModel(const Model& model) {\n  LoopModel lm;\n";
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const Loop& L = loops[l];
    o << "  lm.predPlacement[" << l << "] = " << se3(L.Rp, L.pp) << ";\n";
    o << "  lm.succPlacement[" << l << "] = " << se3(L.Rs, L.ps) << ";\n";
    o << "  lm.names[" << l << "] = kLoopNames[" << l << "];\n";
  }
  o << "  static Data data;  // one-off workspace (a few tens of kB: not a stack temporary)\n";
  o << "  LoopData ld;\n  spwbc::initializeLoopModel(model, data, lm, ld, referenceConfiguration());\n";
  o << "  return lm;\n}\n\n";

  // frames
  o << "/// Named frames from the <site>s: body + placement in the body frame.\n";
  o << "struct Frame {\n  int body;\n  spwbc::SE3 placement;\n  const char* name;\n};\n";
  o << "struct Frames {\n  static constexpr int NF = " << frames.size() << ";\n";
  for (std::size_t f = 0; f < frames.size(); ++f) o << "  static constexpr int " << frames[f].id << " = " << f << ";\n";
  o << "};\n";
  o << "inline std::array<Frame, Frames::NF> makeFrames() {\n  return {{";
  for (std::size_t f = 0; f < frames.size(); ++f)
    o << (f ? "," : "") << "\n      Frame{" << frames[f].body << ", " << se3(frames[f].R, frames[f].p) << ", \"" << frames[f].name << "\"}";
  o << "}};\n}\n\n";

  // contact polygons
  o << "/// Contact polygons: sites or sphere geoms named <polygon>_<k> (k = 0, 1, ...) where <polygon>\n";
  o << "/// ends in \"foot\" or \"sole\"; vertex k is the site position or the sphere's lowest point (centre -\n";
  o << "/// radius along the body z), in the body frame, in the order of k.\n";
  o << "struct ContactPolygon {\n  static constexpr int MAX_VERTICES = " << std::max<std::size_t>(maxVerts, 1) << ";\n";
  o << "  int body;\n  int n;\n  std::array<spwbc::Vector3, MAX_VERTICES> vertices;\n  const char* name;\n};\n";
  o << "struct Contacts {\n  static constexpr int NP = " << polys.size() << ";\n";
  {
    int k = 0;
    for (auto& [key, P] : polys) o << "  static constexpr int " << P.id << " = " << k++ << ";\n";
  }
  o << "};\n";
  o << "inline std::array<ContactPolygon, Contacts::NP> makeContactPolygons() {\n";
  o << "  std::array<ContactPolygon, Contacts::NP> c{};\n";
  {
    int k = 0;
    for (auto& [key, P] : polys) {
      o << "  c[" << k << "].body = " << P.body << ";\n  c[" << k << "].n = " << P.vertices.size() << ";\n";
      o << "  c[" << k << "].name = \"" << P.name << "\";\n";
      for (std::size_t v = 0; v < P.vertices.size(); ++v)
        o << "  c[" << k << "].vertices[" << v << "] = " << vec3(P.vertices[v].second) << ";\n";
      ++k;
    }
  }
  o << "  return c;\n}\n\n";
  for (const std::string& g : ankleGeometry) o << g;
  o << "}  // namespace " << ns << "\n";

  std::ofstream out(opt.output);
  if (!out) {
    std::fprintf(stderr, "%s: error: cannot write\n", opt.output.c_str());
    return 1;
  }
  out << o.str();
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
