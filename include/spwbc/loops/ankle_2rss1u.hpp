#pragma once
/// @file ankle_2rss1u.hpp
/// The 2RSS-1U parallel ankle (paper Fig. 1-2, Zhou & Tsagarakis 2018): a universal joint
/// (pitch about the shank y axis, then roll about the pitch body's x axis) carries the foot; two
/// motors on the shank turn cranks (R) whose tips carry ball joints (S) to rods whose far ends meet
/// the foot at ball joints (S). In the spanning tree the two far ball joints are cut: two
/// spherical closures, 6 loop rows.
///
///   Ankle2RSS1U<Shank, First[, PitchJoint, RollJoint, CrankJoint]>
///                                 the six bodies (First .. First+5) hung below body Shank:
///     First+0 pitch   revolute y  passive  serial     (universal-joint cross)
///     First+1 roll    revolute x  passive  serial     (foot)
///     First+2 motor_a revolute    actuated parallel   (crank A)
///     First+3 rod_a   spherical   passive  parallel   (at crank A's tip; rod along -z of its frame)
///     First+4 motor_b revolute    actuated parallel
///     First+5 rod_b   spherical   passive  parallel
///   closures: SphericalClosure<rod_a, roll>, SphericalClosure<rod_b, roll>
///     (predecessor = rod, point (0,0,-L) in the rod frame; successor = foot, the attachment point)
///
///   Ankle2RSS1UClosedForm          the closed-form IK and 2×2 actuator Jacobian, written from the
///                                  geometry alone (it does not use the tree or the loop code).
///   Ankle2RSS1UStandalone          an ankle alone on a fixed shank (7 bodies, nv = 10, NC = 6).
#include <cmath>
#include <numbers>

#include "spwbc/loops/mechanism.hpp"
#include "spwbc/model/model.hpp"

namespace spwbc {

/// Geometry of one 2RSS-1U ankle, assembled (loops closed) at motor angles 0, pitch = roll = 0.
struct Ankle2RSS1UGeometry {
  Vector3 ujoint = Vector3(0, 0, -0.38);                                   ///< U-joint centre, shank frame
  Vector3 pitch_axis = Vector3::UnitY();  ///< U-joint's first axis, shank frame (unit)
  Vector3 roll_axis = Vector3::UnitX();   ///< its second axis, in the pitch (cross) body's frame (unit)
  Vector3 crank_pivot[2] = {Vector3(0, 0.035, -0.08), Vector3(0, -0.035, -0.18)};  ///< motor pivots, shank frame
  Vector3 crank_axis[2] = {Vector3::UnitY(), Vector3::UnitY()};           ///< motor axes, shank frame (unit)
  Vector3 crank_zero_dir[2] = {-Vector3::UnitX(), -Vector3::UnitX()};     ///< crank direction at angle 0 (⟂ axis)
  Scalar crank_length[2] = {0.05, 0.05};                                    ///< c_i
  Scalar rod_length[2] = {0.32, 0.22};                                      ///< L_i (A long, B short)
  Vector3 foot_attach[2] = {Vector3(-0.05, 0.035, -0.02), Vector3(-0.05, -0.035, -0.02)};  ///< foot frame
  Scalar pitch_limits[2] = {-50 * std::numbers::pi / 180, 30 * std::numbers::pi / 180};
  Scalar roll_limits[2] = {-25 * std::numbers::pi / 180, 25 * std::numbers::pi / 180};
  Scalar motor_limits[2][2] = {{-1.5, 1.5}, {-1.5, 1.5}};  ///< per motor (A, B): {lower, upper} [rad]
  Scalar motor_velocity[2] = {20, 20};                      ///< per motor [rad/s]
  Scalar motor_effort[2] = {60, 60};                        ///< per motor [N·m]

  /// Crank tip at motor angle 0 (shank frame).
  Vector3 crankTip0(int i) const { return crank_pivot[i] + crank_length[i] * crank_zero_dir[i]; }
  /// Attachment point at pitch = roll = 0 (shank frame).
  Vector3 attach0(int i) const { return ujoint + foot_attach[i]; }
  /// Largest | |attach0 - tip0| - L | over the two rods: 0 when the geometry closes at neutral.
  Scalar assemblyError() const {
    Scalar e = 0;
    for (int i = 0; i < 2; ++i) e = std::max(e, std::abs((attach0(i) - crankTip0(i)).norm() - rod_length[i]));
    return e;
  }
};

/// Spatial inertias of the ankle's bodies, each about its body-frame origin in body axes (the
/// user's; addToModel copies them). ankleBoxInertias() gives simple boxes / slender rods.
struct Ankle2RSS1UInertias {
  Inertia cross;     ///< U-joint cross (pitch body)
  Inertia foot;      ///< foot (roll body)
  Inertia crank[2];  ///< motor A / B cranks
  Inertia rod[2];    ///< rods A / B (rod along -z of its frame)
};

/// Box / slender-rod inertias for geometry g: the cross a small cube, the foot a box at foot_com,
/// each crank a thin bar centred halfway along it, each rod a slender rod centred at -L/2.
inline Ankle2RSS1UInertias ankleBoxInertias(const Ankle2RSS1UGeometry& g, Scalar cross_mass = 0.1,
                                            Scalar foot_mass = 1.2, const Vector3& foot_com = Vector3(0.03, 0, -0.04),
                                            const Vector3& foot_inertia = Vector3(0.001, 0.004, 0.0045),
                                            Scalar crank_mass = 0.05, Scalar rod_mass = 0.05) {
  auto box = [](Scalar mass, const Vector3& c, const Vector3& I) {
    return Inertia::FromMassComInertia(mass, c, I.asDiagonal());
  };
  Ankle2RSS1UInertias in;
  in.cross = box(cross_mass, Vector3::Zero(), Vector3::Constant(2e-5));
  in.foot = box(foot_mass, foot_com, foot_inertia);
  for (int i = 0; i < 2; ++i) {
    const Scalar c = g.crank_length[i], L = g.rod_length[i];
    in.crank[i] = box(crank_mass, 0.5 * c * g.crank_zero_dir[i], Vector3(1e-6, 1.2e-5, 1.2e-5));
    in.rod[i] = box(rod_mass, Vector3(0, 0, -0.5 * L), Vector3(rod_mass * L * L / 12, rod_mass * L * L / 12, 2e-6));
  }
  return in;
}

/// PitchJoint, RollJoint and CrankJoint are the revolute joint types of the U-joint's two axes and
/// of the two motors: JointRevolute (axis from the geometry, at run time) or, when the geometry's
/// axis is a coordinate axis of the joint frame, the matching JointRevoluteX/Y/Z, whose kernels are
/// cheaper (model/joint_kernels.hpp). The types must agree with the geometry's axes
/// (Model::axesMatchJointTypes() checks it after addToModel).
template <int Shank, int First, class PitchJoint = JointRevolute, class RollJoint = JointRevolute,
          class CrankJoint = JointRevolute>
struct Ankle2RSS1U {
  static_assert(PitchJoint::kind == JointKind::Revolute && RollJoint::kind == JointKind::Revolute &&
                    CrankJoint::kind == JointKind::Revolute,
                "Ankle2RSS1U: the U-joint axes and the motors are revolute joints");
  static constexpr int shank = Shank;
  static constexpr int pitch = First, roll = First + 1;
  static constexpr int motor[2] = {First + 2, First + 4};
  static constexpr int rod[2] = {First + 3, First + 5};
  static constexpr int NB = 6;

  using Links = std::tuple<Link<PitchJoint, Shank, Actuation::Passive, Mechanism::Serial>,        // pitch
                           Link<RollJoint, First, Actuation::Passive, Mechanism::Serial>,         // roll
                           Link<CrankJoint, Shank, Actuation::Actuated, Mechanism::Parallel>,     // motor_a
                           Link<JointSpherical, First + 2, Actuation::Passive, Mechanism::Parallel>,  // rod_a
                           Link<CrankJoint, Shank, Actuation::Actuated, Mechanism::Parallel>,     // motor_b
                           Link<JointSpherical, First + 4, Actuation::Passive, Mechanism::Parallel>>; // rod_b
  using Closures = std::tuple<SphericalClosure<First + 3, First + 1>, SphericalClosure<First + 5, First + 1>>;

  /// Rotation of rod i's joint frame in the crank frame such that the rod's -z axis points from the
  /// crank tip to the attachment point at the assembly configuration.
  static Matrix3 rodFrame(const Ankle2RSS1UGeometry& g, int i) {
    const Vector3 z = -(g.attach0(i) - g.crankTip0(i)).normalized();
    const Vector3 a = std::abs(z.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
    const Vector3 x = (a - a.dot(z) * z).normalized();
    Matrix3 R;
    R.col(0) = x;
    R.col(1) = z.cross(x);
    R.col(2) = z;
    return R;  // identity when the rod hangs straight down (the reference biped)
  }

  /// The template's links must be bodies First, First + 1, ... of Tree (mechanism.hpp).
  template <class Tree>
  static constexpr void checkPlacement() {
    static_assert(linksPlacedAt<Tree, First, Links>(),
                  "Ankle2RSS1U<Shank, First>: its six Links must be bodies First .. First+5 of the tree; "
                  "append them where the tree has First bodies");
  }

  /// Joint placements, axes, inertias (the user's, copied), limits (per motor from g) and names
  /// (if given) of the ankle's six bodies.
  template <class Tree>
  static void addToModel(Model<Tree>& m, const Ankle2RSS1UGeometry& g, const Ankle2RSS1UInertias& in,
                         const char* const* names = nullptr) {
    checkPlacement<Tree>();
    m.setJoint(pitch, SE3(Matrix3::Identity(), g.ujoint), g.pitch_axis, in.cross);
    m.setJoint(roll, SE3(), g.roll_axis, in.foot);
    m.setJointLimits(pitch, g.pitch_limits[0], g.pitch_limits[1], 15, 0);
    m.setJointLimits(roll, g.roll_limits[0], g.roll_limits[1], 15, 0);
    for (int i = 0; i < 2; ++i) {
      m.setJoint(motor[i], SE3(Matrix3::Identity(), g.crank_pivot[i]), g.crank_axis[i], in.crank[i]);
      m.jointPlacement[std::size_t(rod[i])] = SE3(rodFrame(g, i), g.crank_length[i] * g.crank_zero_dir[i]);
      m.inertia[std::size_t(rod[i])] = in.rod[i];
      m.setJointLimits(motor[i], g.motor_limits[i][0], g.motor_limits[i][1], g.motor_velocity[i], g.motor_effort[i]);
      const int iq = Tree::idx_q[std::size_t(rod[i])], iv = Tree::idx_v[std::size_t(rod[i])];
      m.lowerPositionLimit.template segment<4>(iq).setConstant(-1.0);
      m.upperPositionLimit.template segment<4>(iq).setConstant(1.0);
      m.velocityLimit.template segment<3>(iv).setConstant(30);
      m.effortLimit.template segment<3>(iv).setZero();
    }
    if (names) {
      m.names[pitch] = names[0];
      m.names[roll] = names[1];
      m.names[std::size_t(motor[0])] = names[2];
      m.names[std::size_t(rod[0])] = names[3];
      m.names[std::size_t(motor[1])] = names[4];
      m.names[std::size_t(rod[1])] = names[5];
    }
  }
  /// The same with ankleBoxInertias(g).
  template <class Tree>
  static void addToModel(Model<Tree>& m, const Ankle2RSS1UGeometry& g) {
    addToModel(m, g, ankleBoxInertias(g));
  }

  /// Closure frames of the ankle's two loops, stored as loops `first_loop` (rod A) and
  /// `first_loop + 1` (rod B) of the loop model.
  template <class LS>
  static void addToLoopModel(LoopModel<LS>& lm, int first_loop, const Ankle2RSS1UGeometry& g,
                             const char* name_a = "ankle_rod_a", const char* name_b = "ankle_rod_b") {
    checkPlacement<typename LS::Tree>();
    static_assert(containsClosures<LS, Closures>(), "Ankle2RSS1U<Shank, First>: the loop set lacks its Closures");
    for (int i = 0; i < 2; ++i) {
      const std::size_t l = std::size_t(first_loop + i);
      lm.predPlacement[l] = SE3(Matrix3::Identity(), Vector3(0, 0, -g.rod_length[i]));
      lm.succPlacement[l] = SE3(Matrix3::Identity(), g.foot_attach[i]);
      lm.names[l] = i == 0 ? name_a : name_b;
    }
  }
};

/// An ankle alone: a fixed shank (body 0) and the six ankle bodies (1..6); 2 spherical loops.
struct Ankle2RSS1UStandalone {
  using Mech = Ankle2RSS1U<0, 1>;
  using Tree = AppendLinks_t<spwbc::Tree<Link<JointFixed, -1, Actuation::Unactuated>>, Mech::Links>;
  using Loops = MakeLoopSet_t<Tree, Mech::Closures>;
  using ModelT = Model<Tree>;
  using DataT = Data<Tree>;
  static constexpr const char* names[7] = {"shank", "ankle_pitch", "ankle_roll", "motor_a", "rod_a", "motor_b", "rod_b"};

  static ModelT makeModel(const Ankle2RSS1UGeometry& g) { return makeModel(g, ankleBoxInertias(g)); }
  static ModelT makeModel(const Ankle2RSS1UGeometry& g, const Ankle2RSS1UInertias& in) {
    ModelT m;
    m.names[0] = names[0];
    m.inertia[0] = Inertia::FromMassComInertia(2.6, Vector3(0, 0, -0.12), Vector3(0.03, 0.03, 0.004).asDiagonal());
    Mech::addToModel(m, g, in, names + 1);
    return m;
  }
  static LoopModel<Loops> makeLoops(const Ankle2RSS1UGeometry& g) {
    LoopModel<Loops> lm;
    Mech::addToLoopModel(lm, 0, g, "rod_a", "rod_b");
    return lm;
  }
  // Coordinate / velocity indices of the standalone tree.
  static constexpr int q_pitch = 0, q_roll = 1, q_motor[2] = {2, 7}, q_rod[2] = {3, 8};
  static constexpr int v_pitch = 0, v_roll = 1, v_motor[2] = {2, 6}, v_rod[2] = {3, 7};
};

/// Closed-form kinematics of a 2RSS-1U ankle (after Zhou & Tsagarakis 2018), from the geometry only.
///
/// Foot orientation R(p, r) = exp(p [a_p]×) exp(r [a_r]×) (= Ry(p) Rx(r) for the default axes);
/// attachment point A_i = u + R f_i; crank tip T_i(θ) = P_i + c_i (cosθ e_i + sinθ w_i) with e_i the zero direction and w_i = axis_i × e_i.
/// The rod constraint |A_i - T_i(θ_i)|² = L_i² with d = A_i - P_i expands to
///     a cosθ + b sinθ = k,   a = d·e_i,  b = d·w_i,  k = (|d|² + c_i² - L_i²) / (2 c_i),
/// so θ_i = atan2(b, a) ± acos(k / √(a² + b²)) (unreachable if |k| > √(a² + b²)); the sign is the
/// branch that gives θ ≈ 0 at the assembly pose. Differentiating G_i = |A_i - T_i|² - L_i² = 0:
///     θ̇_i = [ρ_i·∂A_i/∂p, ρ_i·∂A_i/∂r] / (ρ_i·∂T_i/∂θ) · [ṗ; ṙ],   ρ_i = A_i - T_i,
///     ∂A/∂p = a_p × (R f),  ∂A/∂r = (R_p a_r) × (R f),  ∂T/∂θ = c (-sinθ e + cosθ w),
/// i.e. θ̇ = J [ṗ; ṙ] and, by virtual power with massless rods, τ_serial = Jᵀ τ_motor.
class Ankle2RSS1UClosedForm {
 public:
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Mat2 = Eigen::Matrix<Scalar, 2, 2>;

  explicit Ankle2RSS1UClosedForm(const Ankle2RSS1UGeometry& g) : g_(g) {
    for (int i = 0; i < 2; ++i) {
      branch_[i] = 1.0;
      Scalar tp = 0, tm = 0;
      const bool okp = solveOne(i, 0, 0, tp);
      branch_[i] = -1.0;
      const bool okm = solveOne(i, 0, 0, tm);
      branch_[i] = (okp && (!okm || std::abs(tp) <= std::abs(tm))) ? 1.0 : -1.0;
    }
  }

  /// Foot rotation in the shank frame: R = exp(pitch [a_p]×) exp(roll [a_r]×) (a_p, a_r the
  /// geometry's pitch / roll axes; y and x by default: R = Ry(pitch) Rx(roll)).
  Matrix3 footRotation(Scalar pitch, Scalar roll) const {
    return (Eigen::AngleAxis<Scalar>(pitch, g_.pitch_axis) * Eigen::AngleAxis<Scalar>(roll, g_.roll_axis))
        .toRotationMatrix();
  }
  Vector3 attach(int i, Scalar pitch, Scalar roll) const { return g_.ujoint + footRotation(pitch, roll) * g_.foot_attach[i]; }
  Vector3 crankTip(int i, Scalar theta) const {
    const Vector3 e = g_.crank_zero_dir[i], w = g_.crank_axis[i].cross(e);
    return g_.crank_pivot[i] + g_.crank_length[i] * (std::cos(theta) * e + std::sin(theta) * w);
  }

  /// Motor angles for a foot pitch / roll; false if a rod cannot reach (θ left unchanged then).
  bool motorAngles(Scalar pitch, Scalar roll, Vec2& theta) const {
    Vec2 t;
    for (int i = 0; i < 2; ++i)
      if (!solveOne(i, pitch, roll, t[i])) return false;
    theta = t;
    return true;
  }

  /// Actuator Jacobian θ̇ = J [ṗ; ṙ] at (pitch, roll) with motor angles θ (from motorAngles).
  /// Returns false at a transmission singularity (a crank tip moving perpendicular to its rod).
  bool jacobian(Scalar pitch, Scalar roll, const Vec2& theta, Mat2& J) const {
    const Matrix3 Rp = Eigen::AngleAxis<Scalar>(pitch, g_.pitch_axis).toRotationMatrix();
    const Matrix3 R = footRotation(pitch, roll);
    for (int i = 0; i < 2; ++i) {
      const Vector3 Rf = R * g_.foot_attach[i];
      const Vector3 rho = g_.ujoint + Rf - crankTip(i, theta[i]);
      const Vector3 e = g_.crank_zero_dir[i], w = g_.crank_axis[i].cross(e);
      const Vector3 dT = g_.crank_length[i] * (-std::sin(theta[i]) * e + std::cos(theta[i]) * w);
      const Scalar den = rho.dot(dT);
      if (std::abs(den) < 1e-9 * rho.norm() * g_.crank_length[i]) return false;
      J(i, 0) = rho.dot(g_.pitch_axis.cross(Rf)) / den;          // ∂(R f)/∂pitch = a_p × R f
      J(i, 1) = rho.dot((Rp * g_.roll_axis).cross(Rf)) / den;    // ∂(R f)/∂roll = (R_p a_r) × R f
    }
    return true;
  }

  /// Motor rates from pitch / roll rates.
  bool motorRates(Scalar pitch, Scalar roll, const Vec2& theta, const Vec2& serial_rates, Vec2& rates) const {
    Mat2 J;
    if (!jacobian(pitch, roll, theta, J)) return false;
    rates = J * serial_rates;
    return true;
  }
  /// Serial (pitch, roll) torques produced by motor torques: τ_serial = Jᵀ τ_motor.
  bool serialTorques(Scalar pitch, Scalar roll, const Vec2& theta, const Vec2& tau_motor, Vec2& tau_serial) const {
    Mat2 J;
    if (!jacobian(pitch, roll, theta, J)) return false;
    tau_serial = J.transpose() * tau_motor;
    return true;
  }
  /// Motor torques that produce serial torques: τ_motor = J⁻ᵀ τ_serial.
  bool motorTorques(Scalar pitch, Scalar roll, const Vec2& theta, const Vec2& tau_serial, Vec2& tau_motor) const {
    Mat2 J;
    if (!jacobian(pitch, roll, theta, J)) return false;
    const Scalar det = J.determinant();
    if (std::abs(det) < 1e-12) return false;
    tau_motor = J.transpose().inverse() * tau_serial;
    return true;
  }
  const Ankle2RSS1UGeometry& geometry() const { return g_; }

 private:
  bool solveOne(int i, Scalar pitch, Scalar roll, Scalar& theta) const {
    const Vector3 d = attach(i, pitch, roll) - g_.crank_pivot[i];
    const Vector3 e = g_.crank_zero_dir[i], w = g_.crank_axis[i].cross(e);
    const Scalar c = g_.crank_length[i], L = g_.rod_length[i];
    const Scalar a = d.dot(e), b = d.dot(w);
    const Scalar k = (d.squaredNorm() + c * c - L * L) / (2 * c);
    const Scalar rho = std::hypot(a, b);
    if (!(rho > 0) || std::abs(k) > rho) return false;
    Scalar t = std::atan2(b, a) + branch_[i] * std::acos(k / rho);
    if (t > std::numbers::pi) t -= 2 * std::numbers::pi;
    if (t <= -std::numbers::pi) t += 2 * std::numbers::pi;
    theta = t;
    return true;
  }
  Ankle2RSS1UGeometry g_;
  Scalar branch_[2] = {1.0, 1.0};
};

}  // namespace spwbc
