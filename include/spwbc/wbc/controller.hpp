#pragma once
/// @file controller.hpp
/// One whole-body controller template for any robot description (wbc/description.hpp), any
/// formulation and any task stack:
///
///   Wbc<D, Formulation::FD,  Stack>   FD-WBC: ξ = [v̇ (NV), λ_l, λ_c], eq. 6 in level 0
///   Wbc<D, Formulation::RD,  Stack>   RD-WBC (Sec. IV-C): ξ = [v̇_bs, λ_l, λ_c], parallel v̇ ≡ 0
///   Wbc<D, Formulation::DMC, Stack>   DMC (Fig. 3): the Serial WBC on the derived serial model
///                                     (wbc/serial_model.hpp), then τ_motor = M⁻ᵀ τ_serial
///
/// It owns one ModeProblem (one fixed-size HQP) per contact mode of D::Modes, the tick's
/// kinematics fill, the mode dispatch, the Degraded / fallback policy, output clamping and the
/// statuses. Per tick: check the inputs, compute H, C + g, frames, loops (computeKinematics),
/// solve the active mode's HQP, map (DMC) and clamp the torques.
///
/// Status policy: a failure of a lower-priority HQP level (>= 1) is not fatal: WbcStatus::Degraded
/// with the torques of the levels above it (level 0 — dynamics, contacts, torque and friction
/// limits — still holds). On invalid input, a failed level 0 or non-finite torques the tick
/// returns a failure status and WbcOutput::fallback: the last good torques, held for
/// ControllerSettings::fallback_hold_ticks ticks, then zero. Output torques (WbcOutput::tau) are
/// always finite and clamped to the motor limits; WbcOutput::tau_unclamped is the solution's
/// (RD / FD: Π_a e(ξ*), DMC: the mapped motor torques) and limit_exceeded says whether it was
/// beyond a motor limit (Fig. 7).
///
/// The controller is large (one HQP per mode): create it once, static or on the heap at start-up.
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>

#include "spwbc/loops/constraints.hpp"
#include "spwbc/model/configuration.hpp"
#include "spwbc/wbc/loop_reachable_rows.hpp"
#include "spwbc/wbc/mode_problem.hpp"
#include "spwbc/wbc/status.hpp"

namespace spwbc::wbc {

/// Result of one controller tick, sized by the description.
template <RobotDescription D>
struct WbcOutput {
  using Tree = typename D::Tree;
  static constexpr int NA = Tree::NV_ACTUATED, NV = Tree::NV, NC = D::Loops::NC, NCT = D::Contacts::N;
  static constexpr int NA_SERIAL = SerialTree_t<typename D::Loops>::NV_ACTUATED;
  WbcStatus status = WbcStatus::Ok;
  bool fallback = false;                    ///< tau is the fallback, not this tick's solution
  int mode = 0;
  Vec<NA> tau = Vec<NA>::Zero();            ///< motor torques to the drives (Tree::actuated_v order), clamped
  Vec<NA> tau_unclamped = Vec<NA>::Zero();  ///< this tick's solution before clamping (diagnostic)
  bool limit_exceeded = false;              ///< tau_unclamped beyond a motor limit
  Vec<NA_SERIAL> tau_serial = Vec<NA_SERIAL>::Zero();  ///< DMC: the serial WBC's torques
  Vec<NV> vdot = Vec<NV>::Zero();           ///< v̇* (full model; RD: zeros at the parallel DoFs)
  Vec<NC> lambda_l = Vec<NC>::Zero();       ///< loop forces (FD, RD)
  std::array<Force, std::size_t(NCT)> wrench{};  ///< per contact, world axes, about its frame origin
  qp::QpStatus qp_status = qp::QpStatus::NotSolved;
  int qp_iterations = 0;
  WbcOutput() {
    for (auto& w : wrench) w.setZero();
  }
};

struct ControllerSettings {
  int fallback_hold_ticks = 20;       ///< ticks the last good torques are held on failure, then zero
  Scalar quaternion_tolerance = 1e-3; ///< | |q_base| − 1 | above which the state is InvalidInput
  Scalar rotation_tolerance = 1e-6;   ///< ‖RᵀR − I‖∞ of a reference rotation above which it is invalid
  /// Bounds past which a finite input is absurd (InvalidInput); far beyond any motion of a legged
  /// robot, they catch unit errors, garbage and overflow, not aggressive but real references.
  Scalar velocity_limit_factor = 10;          ///< |v_i| > factor · Model::velocityLimit[i]
  Scalar max_reference_position = 1e3;        ///< |p| of a frame / CoM reference [m]
  Scalar max_reference_velocity = 1e2;        ///< |twist|, |v| references [m/s, rad/s]
  Scalar max_reference_acceleration = 1e4;    ///< |accel| feed-forward [m/s², rad/s²]
  Scalar max_reference_wrench_factor = 10;    ///< |wrench| reference / (total weight)
  /// ‖φ_l(q)‖∞ (eqs. 1-2, m and rad) above which the loops count as open (LoopsOpen): the
  /// controller linearises the loops about a closed q (MuJoCo's soft loops stay below 1e-4).
  Scalar max_loop_residual = 1e-2;
};

namespace detail {
/// Fallback bookkeeping: hold the last good torques for a while, then zero. The age saturates, so
/// uptime cannot overflow it.
template <int NA>
struct Fallback {
  Vec<NA> last = Vec<NA>::Zero();
  std::int32_t age = std::numeric_limits<std::int32_t>::max();
  void good(const Vec<NA>& tau) {
    last = tau;
    age = 0;
  }
  template <class Out>
  void apply(Out& out, WbcStatus s, int hold) {
    out.status = s;
    out.fallback = true;
    if (age < std::numeric_limits<std::int32_t>::max()) ++age;
    if (age <= hold) out.tau = last; else out.tau.setZero();
  }
};
inline bool isRotation(const Matrix3& R, Scalar tol) {
  return ((R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff() <= tol) && R.determinant() > 0;
}
}  // namespace detail

template <RobotDescription D, Formulation F, class Stack>
class Wbc {
  static_assert(DescriptionChecks<D>::ok);
  static_assert(F == Formulation::FD || F == Formulation::RD || F == Formulation::DMC,
                "Wbc: the formulation is FD, RD or DMC");

 public:
  using Description = D;
  using Tree = typename D::Tree;
  using Loops = typename D::Loops;
  static constexpr Formulation formulation = F;
  static constexpr bool kDmc = F == Formulation::DMC;
  /// The description the HQPs are written on: D, or its serial model for DMC.
  using ProblemDescription = std::conditional_t<kDmc, SerialDescription<D>, D>;
  using PTree = typename ProblemDescription::Tree;
  using PLoops = typename ProblemDescription::Loops;
  static constexpr Formulation kProblemFormulation = kDmc ? Formulation::Serial : F;
  static constexpr int NQ = Tree::NQ, NV = Tree::NV, NA = Tree::NV_ACTUATED, NPA = PTree::NV_ACTUATED;
  static constexpr int NFR = D::Frames::N, NCT = D::Contacts::N, NMODES = D::Modes::N;
  template <int M>
  using Problem = ModeProblem<ProblemDescription, kProblemFormulation, Stack, M>;
  using Kin = WbcKinematics<PTree, PLoops::NC, NFR, NCT>;
  using Output = WbcOutput<D>;
  using Refs = References<D>;
  using Tasks = typename Stack::Tasks;

 private:
  template <class Seq>
  struct ProblemTuple;
  template <int... M>
  struct ProblemTuple<std::integer_sequence<int, M...>> {
    using type = std::tuple<Problem<M>...>;
  };
  static constexpr auto frame_body_ = [] {
    std::array<int, std::size_t(NFR)> r{};
    constexpr auto map = ModeTraits<ProblemDescription, kProblemFormulation, 0>::body_map;
    for (int f = 0; f < NFR; ++f) r[std::size_t(f)] = map[std::size_t(D::Frames::body[std::size_t(f)])];
    return r;
  }();
  static_assert([] {
    for (int b : frame_body_)
      if (b < 0) return false;
    return true;
  }(), "DMC: every operational frame must be on a serial body (the serial model has no parallel bodies)");
  struct Empty {};
  using SerialModelStorage = std::conditional_t<kDmc, Model<PTree>, Empty>;
  using MechanismStorage = std::conditional_t<kDmc, MechanismMap<Loops>, Empty>;
  using FullDataStorage = std::conditional_t<kDmc, Data<Tree>, Empty>;
  using FullLoopDataStorage = std::conditional_t<kDmc, LoopData<Loops>, Empty>;

 public:
  ControllerSettings settings;
  Kin kin;                     ///< the last tick's model quantities (problem tree)
  Data<PTree> data;
  LoopData<PLoops> loop_data;

  /// FD / RD: the full model. DMC: the serial model is derived from `model` (parallel inertias
  /// lumped at q_assembly, a closed configuration; default: the neutral one).
  Wbc(const Model<Tree>& model, const LoopModel<Loops>& loops, const RobotParameters<D>& params)
      : Wbc(model, loops, params, neutral(model)) {}
  Wbc(const Model<Tree>& model, const LoopModel<Loops>& loops, const RobotParameters<D>& params,
      const Vec<NQ>& q_assembly);
  Wbc(const Wbc&) = delete;
  Wbc& operator=(const Wbc&) = delete;

  /// False if the set-up failed (DMC: the mechanism Jacobian was singular at q_assembly).
  bool ok() const { return ok_; }
  /// The model the HQPs are written on (the serial model for DMC).
  const Model<PTree>& problemModel() const { return *pmodel_; }
  const RobotParameters<D>& parameters() const { return params_; }

  /// The task object of type T (gains, weights), unique in the stack.
  template <class T>
  T& task() { return std::get<T>(tasks_); }
  template <class T>
  const T& task() const { return std::get<T>(tasks_); }
  Tasks& tasks() { return tasks_; }

  /// The problem of mode M (its HQP, E, results), for tests and benchmarks.
  template <int M>
  Problem<M>& problem() { return std::get<M>(problems_); }
  /// Calls f(problem) for every mode's problem (e.g. to set every HQP's settings).
  template <class Fn>
  void forEachProblem(Fn&& f) {
    std::apply([&](auto&... p) { (f(p), ...); }, problems_);
  }

  /// Problem-tree torque limits (DMC: the serial box of the loop-driven joints).
  const Vec<NPA>& torqueLimit() const { return tau_hi_; }
  /// Motor torque limits of the full robot (Tree::actuated_v order): the clamp of WbcOutput::tau.
  const Vec<NA>& motorLimit() const { return motor_hi_; }

  /// Model quantities of one tick (dynamics, frames, loops; γ only for FD) at the problem tree's
  /// state (DMC: the serial part of (q, v)).
  void computeKinematics(const Vec<NQ>& q, const Vec<NV>& v);
  /// γ of eq. 6 (the JDT of Table V), after computeKinematics' bias accelerations.
  void computeJdt();

  /// One control tick: checks, model quantities, the mode's task stack, HQP, torques (eq. 16).
  WbcStatus tick(const Vec<NQ>& q, const Vec<NV>& v, const Refs& ref, Output& out);

  /// Fills the HQP of ref.mode for (q, v, ref) as tick() would, without solving (benchmarks:
  /// time problem<M>().hqp.solve(true) on consecutive ticks). False on invalid input.
  bool prepare(const Vec<NQ>& q, const Vec<NV>& v, const Refs& ref);

 private:
  const Model<Tree>& model_;
  const LoopModel<Loops>& loops_;
  RobotParameters<D> params_;
  SerialModelStorage serial_model_{};
  const Model<PTree>* pmodel_ = nullptr;
  MechanismStorage map_{};
  FullDataStorage full_data_{};
  FullLoopDataStorage full_loop_data_{};
  Vec<PTree::NQ> qs_ = Vec<PTree::NQ>::Zero();
  Vec<PTree::NV> vs_ = Vec<PTree::NV>::Zero();
  bool ok_ = true;
  Tasks tasks_{};
  typename ProblemTuple<std::make_integer_sequence<int, NMODES>>::type problems_;
  Vec<NPA> tau_lo_, tau_hi_;
  Vec<NA> motor_hi_;
  Scalar weight_ = 0;  ///< total mass × |g| (the bound of the wrench references)
  std::array<int, std::size_t(Tree::NB)> full_idx_q_{}, full_idx_v_{};
  detail::Fallback<NA> fallback_;

  /// RD: the passive parallel DoFs (no acceleration variable) and the basis of the rows of eq. 14
  /// kept there (wbc/loop_reachable_rows.hpp), computed per tick from J_l.
  static constexpr int NPP = F == Formulation::RD ? PTree::NV_PASSIVE_PARALLEL : 0;
  Mat<NPP, NPP> Bpp_ = Mat<NPP, NPP>::Zero();
  int rpp_ = 0;

  static constexpr auto body_map_ = ModeTraits<ProblemDescription, kProblemFormulation, 0>::body_map;
  static constexpr std::array<int, std::size_t(NCT)> contact_frame_ = D::Contacts::frame;
  static constexpr std::array<int, std::size_t(NCT)> contact_nvert_ = D::Contacts::nvert;
  static constexpr std::array<int, std::size_t(NCT)> contact_dim_ = D::Contacts::dim;

  WbcStatus checkInputs(const Vec<NQ>& q, const Vec<NV>& v, const Refs& ref) const;
  /// After computeKinematics: LoopsOpen if the state's loops are far from closed.
  WbcStatus checkClosure() const;

  TaskContext tickContext(const Refs& ref) const;

  template <class Pb>
  WbcStatus solveMode(Pb& pb, const TaskContext& c, Output& out);

  /// DMC: full motor torques from the serial solution: serial actuated joints 1:1, the motors of
  /// the loops by τ_motor = M⁻ᵀ τ_S with M at the tick's (closed) q, from the full model's loop
  /// Jacobian that computeKinematics left in full_loop_data_.
  bool mapToMotors(const Vec<NPA>& tau_s, Vec<NA>& tau_m);
};

// Out-of-class definitions: not implicitly inline, so `extern template class Wbc<...>` in a
// header keeps every translation unit but one from compiling a controller (compile time).

template <RobotDescription D, Formulation F, class Stack>
Wbc<D, F, Stack>::Wbc(const Model<Tree>& model, const LoopModel<Loops>& loops, const RobotParameters<D>& params,
                      const Vec<NQ>& q_assembly)
    : model_(model), loops_(loops), params_(params) {
  if constexpr (kDmc) {
    ok_ = makeSerialModel<D>(model, loops, full_data_, full_loop_data_, q_assembly, serial_model_);
    pmodel_ = &serial_model_;
  } else {
    pmodel_ = &model_;
  }
  for (int i = 0; i < NPA; ++i) tau_hi_(i) = pmodel_->effortLimit(PTree::actuated_v[std::size_t(i)]);
  tau_lo_ = -tau_hi_;
  for (int i = 0; i < NA; ++i) motor_hi_(i) = model.effortLimit(Tree::actuated_v[std::size_t(i)]);
  weight_ = model.totalMass() * model.gravity.norm();
  for (int i = 0; i < Tree::NB; ++i) {
    full_idx_q_[std::size_t(i)] = Tree::idx_q[std::size_t(i)];
    full_idx_v_[std::size_t(i)] = Tree::idx_v[std::size_t(i)];
  }
}

template <RobotDescription D, Formulation F, class Stack>
void Wbc<D, F, Stack>::computeKinematics(const Vec<NQ>& q, const Vec<NV>& v) {
  if constexpr (kDmc) {
    serialState<Loops>(q, v, qs_, vs_);
    computeWbcKinematics<D>(*pmodel_, data, qs_, vs_, frame_body_, params_, Stack::needs_com, kin);
    if constexpr (Loops::NC > 0) {  // the full model's loops at q: closure check and mapToMotors
      computeJointJacobians(model_, full_data_, q);
      computeLoopJacobian(model_, full_data_, loops_, full_loop_data_);
    }
  } else {
    computeWbcKinematics<D>(*pmodel_, data, q, v, frame_body_, params_, Stack::needs_com, kin);
    if constexpr (PLoops::NC > 0) {
      computeLoopJacobian(*pmodel_, data, loops_, loop_data);  // data.oMi / data.J at q (crba)
      kin.Jl = loop_data.J;
      if constexpr (NPP > 0)
        rpp_ = detail::loopReachableBasis(kin.Jl.data(), PLoops::NC, PTree::passive_parallel_v.data(), NPP,
                                          Bpp_.data());
    }
    if constexpr (F == Formulation::FD) computeJdt();
  }
}

template <RobotDescription D, Formulation F, class Stack>
void Wbc<D, F, Stack>::computeJdt() {
  if constexpr (PLoops::NC > 0 && !kDmc) {
    computeLoopBias(*pmodel_, data, loops_, loop_data);
    kin.gamma = loop_data.gamma;
  }
}

template <RobotDescription D, Formulation F, class Stack>
WbcStatus Wbc<D, F, Stack>::tick(const Vec<NQ>& q, const Vec<NV>& v, const Refs& ref, Output& out) {
  out.mode = ref.mode;
  out.fallback = false;
  const WbcStatus in = checkInputs(q, v, ref);
  if (in != WbcStatus::Ok) {
    fallback_.apply(out, in, settings.fallback_hold_ticks);
    return out.status;
  }
  if (!ok_) {
    fallback_.apply(out, WbcStatus::MappingFailed, settings.fallback_hold_ticks);
    return out.status;
  }
  computeKinematics(q, v);
  if (const WbcStatus cl = checkClosure(); cl != WbcStatus::Ok) {
    fallback_.apply(out, cl, settings.fallback_hold_ticks);
    return out.status;
  }
  const TaskContext c = tickContext(ref);
  WbcStatus st = WbcStatus::InvalidMode;
  [&]<int... M>(std::integer_sequence<int, M...>) {
    (void)((ref.mode == M ? (st = solveMode(std::get<M>(problems_), c, out), true) : false) || ...);
  }(std::make_integer_sequence<int, NMODES>{});
  return st;
}

template <RobotDescription D, Formulation F, class Stack>
bool Wbc<D, F, Stack>::prepare(const Vec<NQ>& q, const Vec<NV>& v, const Refs& ref) {
  if (checkInputs(q, v, ref) != WbcStatus::Ok || !ok_) return false;
  computeKinematics(q, v);
  if (checkClosure() != WbcStatus::Ok) return false;
  const TaskContext c = tickContext(ref);
  [&]<int... M>(std::integer_sequence<int, M...>) {
    (void)((ref.mode == M ? (std::get<M>(problems_).fill(c, kin.H.data(), tasks_), true) : false) || ...);
  }(std::make_integer_sequence<int, NMODES>{});
  return true;
}

template <RobotDescription D, Formulation F, class Stack>
WbcStatus Wbc<D, F, Stack>::checkInputs(const Vec<NQ>& q, const Vec<NV>& v, const Refs& ref) const {
  bool finite = q.allFinite() && v.allFinite() && ref.q.allFinite() && ref.v.allFinite();
  for (const auto& f : ref.frame) finite = finite && f.R.allFinite() && f.p.allFinite() && f.twist.allFinite() && f.accel.allFinite();
  for (const auto& w : ref.wrench) finite = finite && w.allFinite();
  finite = finite && ref.com.p.allFinite() && ref.com.twist.allFinite() && ref.com.accel.allFinite();
  if (!finite) return WbcStatus::NonFiniteInput;
  if (std::abs(q.template segment<4>(3).norm() - 1.0) > settings.quaternion_tolerance) return WbcStatus::InvalidInput;
  for (const auto& f : ref.frame)
    if (!detail::isRotation(f.R, settings.rotation_tolerance)) return WbcStatus::InvalidInput;
  if ((v.cwiseAbs() - settings.velocity_limit_factor * model_.velocityLimit).maxCoeff() > 0) return WbcStatus::InvalidInput;
  const Scalar pmax = settings.max_reference_position, vmax = settings.max_reference_velocity,
               amax = settings.max_reference_acceleration;
  bool sane = ref.v.cwiseAbs().maxCoeff() <= vmax;
  auto saneFrame = [&](const FrameReference& f) {
    return f.p.cwiseAbs().maxCoeff() <= pmax && f.twist.cwiseAbs().maxCoeff() <= vmax &&
           f.accel.cwiseAbs().maxCoeff() <= amax;
  };
  for (const auto& f : ref.frame) sane = sane && saneFrame(f);
  sane = sane && saneFrame(ref.com);
  const Scalar wmax = settings.max_reference_wrench_factor * weight_;
  for (const auto& w : ref.wrench) sane = sane && w.cwiseAbs().maxCoeff() <= wmax;
  if (!sane) return WbcStatus::InvalidInput;
  if (ref.mode < 0 || ref.mode >= NMODES) return WbcStatus::InvalidMode;
  return WbcStatus::Ok;
}

template <RobotDescription D, Formulation F, class Stack>
WbcStatus Wbc<D, F, Stack>::checkClosure() const {
  Scalar r = 0;  // NaN-safe: a NaN residual fails the comparison below
  if constexpr (kDmc && Loops::NC > 0) r = full_loop_data_.phi.cwiseAbs().maxCoeff();
  else if constexpr (!kDmc && PLoops::NC > 0) r = loop_data.phi.cwiseAbs().maxCoeff();
  return r <= settings.max_loop_residual ? WbcStatus::Ok : WbcStatus::LoopsOpen;
}

template <RobotDescription D, Formulation F, class Stack>
TaskContext Wbc<D, F, Stack>::tickContext(const Refs& ref) const {
  TaskContext c;
  c.nv = PTree::NV;
  c.nq = PTree::NQ;
  c.nc = PLoops::NC;
  c.na = PTree::NV_ACTUATED;
  c.np = PTree::NV_PASSIVE;
  c.ncontacts = NCT;
  c.base_v = PTree::base_v.data();
  c.actuated_v = PTree::actuated_v.data();
  c.passive_v = PTree::passive_v.data();
  c.npp = NPP;
  c.rpp = rpp_;
  c.passive_parallel_v = PTree::passive_parallel_v.data();
  c.Bpp = Bpp_.data();
  c.idx_q = PTree::idx_q.data();
  c.idx_v = PTree::idx_v.data();
  c.body_map = body_map_.data();
  c.contact_nvert = contact_nvert_.data();
  c.contact_dim = contact_dim_.data();
  c.contact_frame = contact_frame_.data();
  c.q = kin.q.data();
  c.v = kin.v.data();
  c.nle = kin.nle.data();
  c.Jl = kin.Jl.data();
  c.gamma = kin.gamma.data();
  c.tau_lo = tau_lo_.data();
  c.tau_hi = tau_hi_.data();
  c.frame = kin.frame.data();
  c.twist = kin.twist.data();
  c.dJv = kin.dJv.data();
  c.J = kin.J[0].data();
  c.W = kin.W[0].data();
  c.w_stride = 6 * kMaxContactCoefficients;
  c.com = &kin.com;
  c.com_vel = &kin.com_vel;
  c.com_dJv = &kin.com_dJv;
  c.Jcom = kin.Jcom.data();
  c.frame_ref = ref.frame.data();
  c.wrench_ref = ref.wrench.data();
  c.q_ref = ref.q.data();
  c.v_ref = ref.v.data();
  c.com_ref = &ref.com;
  c.full_idx_q = full_idx_q_.data();
  c.full_idx_v = full_idx_v_.data();
  return c;
}

template <RobotDescription D, Formulation F, class Stack>
bool Wbc<D, F, Stack>::mapToMotors(const Vec<NPA>& tau_s, Vec<NA>& tau_m) {
  if constexpr (kDmc) {
    using ST = SerialTree<Loops>;
    using Map = MechanismMap<Loops>;
    // full DoF -> position in the serial actuated order (or -1)
    static constexpr auto serial_pos = [] {
      std::array<int, std::size_t(NV)> r{};
      for (auto& x : r) x = -1;
      for (int i = 0; i < NPA; ++i) {
        const int ks = PTree::actuated_v[std::size_t(i)];
        const int bs = PTree::bodyOfV(ks);
        const int b = ST::serial_to_full[std::size_t(bs)];
        r[std::size_t(Tree::idx_v[std::size_t(b)] + ks - PTree::idx_v[std::size_t(bs)])] = i;
      }
      return r;
    }();
    static constexpr auto motor_pos = [] {
      std::array<int, std::size_t(NV)> r{};
      for (auto& x : r) x = -1;
      for (int a = 0; a < Map::NAP; ++a) r[std::size_t(Map::motor_v[std::size_t(a)])] = a;
      return r;
    }();
    Vec<Map::NAP> tm = Vec<Map::NAP>::Zero();
    if constexpr (Map::NS > 0) {
      if (!map_.compute(loops_, full_loop_data_)) return false;
      Vec<Map::NS> ts;
      for (int s = 0; s < Map::NS; ++s) ts[s] = tau_s[serial_pos[std::size_t(Map::serial_v[std::size_t(s)])]];
      if (!map_.motorTorques(ts, tm)) return false;
    }
    for (int i = 0; i < NA; ++i) {
      const auto k = std::size_t(Tree::actuated_v[std::size_t(i)]);
      if (serial_pos[k] >= 0) tau_m[i] = tau_s[serial_pos[k]];
      else if (motor_pos[k] >= 0) tau_m[i] = tm[motor_pos[k]];
      else tau_m[i] = 0;
    }
    return true;
  } else {
    (void)tau_s;
    (void)tau_m;
    return true;
  }
}

template <RobotDescription D, Formulation F, class Stack>
template <class Pb>
WbcStatus Wbc<D, F, Stack>::solveMode(Pb& pb, const TaskContext& c, Output& out) {
  pb.solve(c, kin.H.data(), tasks_);
  out.qp_status = pb.status;
  out.qp_iterations = pb.hqp.totalIterations();
  out.wrench = pb.wrench;
  const bool degraded = pb.status != qp::QpStatus::Optimal && pb.hqp.failedLevel() >= 1;
  if (pb.status != qp::QpStatus::Optimal && !degraded) {
    fallback_.apply(out, WbcStatus::QpFailed, settings.fallback_hold_ticks);
    return out.status;
  }
  if constexpr (kDmc) {
    out.tau_serial = pb.tau;
    if (!mapToMotors(pb.tau, out.tau_unclamped)) {
      fallback_.apply(out, WbcStatus::MappingFailed, settings.fallback_hold_ticks);
      return out.status;
    }
    out.vdot.setZero();
    using ST = SerialTree<Loops>;
    for (int i = 0; i < PTree::NB; ++i) {
      const auto b = std::size_t(ST::serial_to_full[std::size_t(i)]);
      for (int k = 0; k < PTree::nvs[std::size_t(i)]; ++k)
        out.vdot(Tree::idx_v[b] + k) = pb.vdot(PTree::idx_v[std::size_t(i)] + k);
    }
    out.lambda_l.setZero();
  } else {
    out.tau_unclamped = pb.tau;
    out.vdot = pb.vdot;
    out.lambda_l = pb.lambda_l;
  }
  if (!out.tau_unclamped.allFinite()) {
    fallback_.apply(out, WbcStatus::NonFiniteOutput, settings.fallback_hold_ticks);
    return out.status;
  }
  out.limit_exceeded = (out.tau_unclamped.cwiseAbs() - motor_hi_).maxCoeff() > 1e-9;
  out.tau = out.tau_unclamped.cwiseMax(-motor_hi_).cwiseMin(motor_hi_);
  out.status = degraded ? WbcStatus::Degraded : WbcStatus::Ok;
  fallback_.good(out.tau);
  return out.status;
}

}  // namespace spwbc::wbc
