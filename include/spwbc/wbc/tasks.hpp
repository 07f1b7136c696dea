#pragma once
/// @file tasks.hpp
/// The task library of the whole-body controllers (Table I and what TSID users expect). A task is
/// a small struct:
///
///   static constexpr TaskType type;                     // Equality, Inequality or Bounds
///   template <class P> static constexpr int rows;       // rows in the problem P (a contact mode)
///   int fill(const TaskContext&, MatRef A, VecRef b, int r) const;              // Equality: A ξ = b
///   int fill(const TaskContext&, MatRef D, VecRef lo, VecRef hi, int r) const;  // Inequality
///   void fill(const TaskContext&, VecRef lb, VecRef ub) const;                  // Bounds (level 0)
///
/// `fill` writes its rows from row r on and returns how many it wrote (== rows<P>); within a
/// priority level the rows are scaled by the task's `weight`. Gains and weights are public
/// members, set at run time (Wbc::task<T>()); references come from the tick's References.
/// The fill bodies depend on no compile-time size (TaskContext), so one task type compiles once
/// for all contact modes.
///
/// P (ModeProblem's traits) provides NV, NVD, NC, NA, NP, NFR (frames), loop_accel, closed_dims (Σ dim of the
/// closed contacts), open_dims (Σ dim of the open ones), body_map (description body -> problem
/// body, -1 if the problem has no such body) and is_variable(v) (DoF v is an acceleration variable).
#include <bit>
#include <cstdint>

#include "spwbc/wbc/task_context.hpp"

namespace spwbc::wbc {

enum class TaskType : std::uint8_t { Equality, Inequality, Bounds };

template <class T>
concept WbcTask = requires {
  { T::type } -> std::convertible_to<TaskType>;
};

// ---------------------------------------------------------------------------------------------
// Level-0 tasks of Table I

/// Floating-base dynamics, eqs. 12-13: Π_b e(ξ) = 0 (6 rows).
struct FloatingBaseDynamics {
  static constexpr TaskType type = TaskType::Equality;
  template <class P>
  static constexpr int rows = 6;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    const CMatMap E = c.Emat();
    for (int i = 0; i < 6; ++i) {
      A.row(r + i) = E.row(c.base_v[i]);
      b(r + i) = -c.nle[c.base_v[i]];
    }
    return 6;
  }
};

/// Non-slipping closed contacts, eq. 17: J_c v̇ + J̇_c v = 0 (6 rows a polygon contact: the whole
/// contact frame; 3 rows a point contact: its origin).
struct ContactNoSlip {
  static constexpr TaskType type = TaskType::Equality;
  template <class P>
  static constexpr int rows = P::closed_dims;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    const int r0 = r;
    for (int k = 0; k < c.ncontacts; ++k) {
      if (!c.contact_active[k]) continue;
      const int f = c.contact_frame[k], d = c.contact_dim[k], first = 6 - d;
      c.selectedColumns(c.frameJ(f), first, d, 1.0, A, r);
      b.segment(r, d) = -c.dJv[f].segment(first, d);
      r += d;
    }
    return r - r0;
  }
};

/// Loop-closure accelerations, eq. 6: J_l v̇ = γ (FD only: RD drops it, Sec. IV-C).
struct LoopAcceleration {
  static constexpr TaskType type = TaskType::Equality;
  template <class P>
  static constexpr int rows = P::loop_accel ? P::NC : 0;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    if (!c.loop_accel) return 0;
    c.selectedColumns(c.loopJ(), 0, c.nc, 1.0, A, r);
    for (int i = 0; i < c.nc; ++i) b(r + i) = c.gamma[i];
    return c.nc;
  }
};

/// Actuator torque limits, eq. 16: τ_min ≤ Π_a e(ξ) ≤ τ_max.
struct ActuatorTorqueLimits {
  static constexpr TaskType type = TaskType::Inequality;
  template <class P>
  static constexpr int rows = P::NA;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef D, VecRef lo, VecRef hi, int r) const {
    const CMatMap E = c.Emat();
    for (int i = 0; i < c.na; ++i) {
      const int dof = c.actuated_v[i];
      D.row(r + i) = E.row(dof);
      lo(r + i) = c.tau_lo[i] - c.nle[dof];
      hi(r + i) = c.tau_hi[i] - c.nle[dof];
    }
    return c.na;
  }
};

/// Friction pyramids of the closed contacts, eq. 15: 0 ≤ λ_c ≤ λ̄ (hard variable bounds).
struct FrictionPyramid {
  static constexpr TaskType type = TaskType::Bounds;
  template <class P>
  static constexpr int rows = 0;
  Scalar max_coefficient = 2000.0;  ///< λ̄ [N]
  SPWBC_NOINLINE void fill(const TaskContext& c, VecRef lb, VecRef ub) const {
    for (int j = c.ix_lc; j < c.nx; ++j) {
      lb(j) = 0.0;
      ub(j) = max_coefficient;
    }
  }
};

/// Joint acceleration limits: |v̇_j| ≤ max_acceleration for every joint DoF that is a variable.
struct JointAccelerationLimits {
  static constexpr TaskType type = TaskType::Inequality;
  template <class P>
  static constexpr int rows = P::NVD - 6;
  Scalar max_acceleration = 500.0;  ///< [rad/s²]
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef D, VecRef lo, VecRef hi, int r) const {
    for (int j = 6; j < c.nvd; ++j) {
      D(r + j - 6, j) = 1.0;
      lo(r + j - 6) = -max_acceleration;
      hi(r + j - 6) = max_acceleration;
    }
    return c.nvd - 6;
  }
};

// ---------------------------------------------------------------------------------------------
// Motion and force tasks

/// Zero torque at the passive joints, eq. 14: w Π_p e(ξ) = 0. In RD the rows at the passive
/// parallel DoFs are those the loop forces reach, w Bᵀ Π_P e(ξ) = 0 (wbc/loop_reachable_rows.hpp),
/// followed by npp − rpp zero rows.
struct PassiveZeroTorque {
  static constexpr TaskType type = TaskType::Equality;
  template <class P>
  static constexpr int rows = P::NP;
  Scalar weight = 10.0;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    const CMatMap E = c.Emat();
    int n = 0;
    for (int i = 0; i < c.np; ++i) {
      const int dof = c.passive_v[i];
      if (c.npp > 0 && c.v_to_x[dof] < 0) continue;  // RD's parallel rows: below
      A.row(r + n) = weight * E.row(dof);
      b(r + n) = -weight * c.nle[dof];
      ++n;
    }
    for (int i = 0; i < c.npp; ++i, ++n) {
      A.row(r + n).setZero();
      b(r + n) = 0;
      if (i >= c.rpp) continue;
      for (int k = 0; k < c.npp; ++k) {
        const Scalar w = weight * c.Bpp[i + std::ptrdiff_t(k) * c.npp];
        if (w == 0) continue;
        const int dof = c.passive_parallel_v[k];
        A.row(r + n) += w * E.row(dof);
        b(r + n) -= w * c.nle[dof];
      }
    }
    return c.np;
  }
};

namespace detail {
/// Rows `mask` (bits of [ω_x ω_y ω_z p_x p_y p_z]) of J v̇ + J̇v = a* (eq. 18's PD law), times w.
SPWBC_NOINLINE inline int fillFrameRows(const TaskContext& c, int f, unsigned mask, const FrameReference& ref, const PdGains& g,
                         Scalar w, MatRef A, VecRef b, int r) {
  const Motion a = pdAcceleration(c.frame[f], c.twist[f], ref, g) - c.dJv[f];
  const CMatMap J = c.frameJ(f);
  int n = 0;
  for (int i = 0; i < 6; ++i) {
    if (!(mask & (1u << i))) continue;
    c.selectedColumns(J, i, 1, w, A, r + n);
    b(r + n) = w * a[i];
    ++n;
  }
  return n;
}
}  // namespace detail

/// Mask bits of a frame task: [ω_x ω_y ω_z p_x p_y p_z].
inline constexpr unsigned kAngular = 0x07, kLinear = 0x38, kAll = 0x3F;

/// Motion of operational frame FrameId (eq. 18; the body task of Table I), rows selected by Mask.
template <int FrameId, unsigned Mask = kAll>
struct FrameTask {
  static_assert(Mask != 0 && Mask <= kAll, "FrameTask: the mask selects rows of [ω; ṗ] (6 bits, at least one)");
  static constexpr TaskType type = TaskType::Equality;
  static constexpr int frame = FrameId;
  template <class P>
  static constexpr int rows = [] {
    static_assert(FrameId >= 0 && FrameId < P::NFR, "FrameTask<FrameId>: the frame id is not a frame of the description");
    return std::popcount(Mask);
  }();
  PdGains gains;
  Scalar weight = 1.0;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    return detail::fillFrameRows(c, FrameId, Mask, c.frame_ref[FrameId], gains, weight, A, b, r);
  }
};

/// The open contacts' frames follow their references (swing feet, eq. 18 for the foot): 6 rows
/// per open polygon contact, 3 (position) per open point contact.
struct OpenContactTracking {
  static constexpr TaskType type = TaskType::Equality;
  template <class P>
  static constexpr int rows = P::open_dims;
  PdGains gains{Vector3::Constant(200), Vector3::Constant(30), Vector3::Constant(400), Vector3::Constant(40)};
  Scalar weight = 1.0;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    const int r0 = r;
    for (int k = 0; k < c.ncontacts; ++k) {
      if (c.contact_active[k]) continue;
      const int f = c.contact_frame[k];
      r += detail::fillFrameRows(c, f, c.contact_dim[k] == 6 ? kAll : kLinear, c.frame_ref[f], gains, weight, A, b, r);
    }
    return r - r0;
  }
};

/// Contact wrench tracking, eq. 19: w W_c λ_c = w F_c^ref for every closed contact (6 rows a
/// polygon, 3 force rows a point contact), about the contact frame origin, world axes.
struct ContactWrenchTracking {
  static constexpr TaskType type = TaskType::Equality;
  template <class P>
  static constexpr int rows = P::closed_dims;
  Scalar weight = 1e-2;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    const int r0 = r;
    for (int k = 0; k < c.ncontacts; ++k) {
      if (!c.contact_active[k]) continue;
      const int d = c.contact_dim[k], first = 6 - d, n = 4 * c.contact_nvert[k];
      const CMatMap Wc = c.wrenchMap(k);
      A.block(r, c.contact_col[k], d, n) = weight * Wc.middleRows(first, d);
      b.segment(r, d) = weight * c.wrench_ref[k].segment(first, d);
      r += d;
    }
    return r - r0;
  }
};

/// Closed-loop constraint-force minimisation: w λ_l = 0 (Table I, level 2).
struct LoopForceMinimisation {
  static constexpr TaskType type = TaskType::Equality;
  template <class P>
  static constexpr int rows = P::NC;
  Scalar weight = 1e-3;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    for (int i = 0; i < c.nc; ++i) {
      A(r + i, c.ix_ll + i) = weight;
      b(r + i) = 0.0;
    }
    return c.nc;
  }
};

/// Centre-of-mass motion: Jcom v̇ + J̇com v = c̈* (PD law of eq. 18 on the CoM position).
struct CenterOfMassTask {
  static constexpr TaskType type = TaskType::Equality;
  static constexpr bool needs_com = true;
  template <class P>
  static constexpr int rows = 3;
  Vector3 kp = Vector3::Constant(100), kd = Vector3::Constant(20);
  Scalar weight = 1.0;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    const Vector3 a = kp.cwiseProduct(c.com_ref->p - *c.com) + kd.cwiseProduct(c.com_ref->twist.tail<3>() - *c.com_vel) +
                      c.com_ref->accel.tail<3>() - *c.com_dJv;
    c.selectedColumns(c.comJ(), 0, 3, weight, A, r);
    b.segment(r, 3) = weight * a;
    return 3;
  }
};

namespace detail {
template <class P, int Body>
constexpr bool postureBodyOk() {
  const int pb = P::body_map[std::size_t(Body)];
  if (pb < 0) return false;
  using T = typename P::Tree;
  if (T::nvs[std::size_t(pb)] != 1 || T::nqs[std::size_t(pb)] != 1) return false;
  return P::is_variable(T::idx_v[std::size_t(pb)]);
}
SPWBC_NOINLINE inline int fillPostureRow(const TaskContext& c, int body, Scalar kp, Scalar kd, Scalar w, MatRef A, VecRef b, int r) {
  const int pb = c.body_map[body];
  const int kv = c.idx_v[pb], kq = c.idx_q[pb];
  const Scalar a = kp * (c.q_ref[c.full_idx_q[body]] - c.q[kq]) + kd * (c.v_ref[c.full_idx_v[body]] - c.v[kv]);
  A(r, c.v_to_x[kv]) = w;
  b(r) = w * a;
  return 1;
}
}  // namespace detail

/// Joint posture of the 1-DoF joints of bodies Bodies... (description body ids): v̇_j = kp (q_ref −
/// q) + kd (v_ref − v), references from References::q / ::v.
template <int... Bodies>
struct JointPosture {
  static_assert(sizeof...(Bodies) > 0, "JointPosture needs at least one body");
  static constexpr TaskType type = TaskType::Equality;
  template <class P>
  static constexpr int rows = [] {
    static_assert((detail::postureBodyOk<P, Bodies>() && ...),
                  "JointPosture: every body must carry a 1-DoF joint whose acceleration is a variable of the "
                  "problem (a serial joint; DMC and RD have no parallel DoFs)");
    return int(sizeof...(Bodies));
  }();
  Scalar kp = 100, kd = 20, weight = 1.0;
  SPWBC_NOINLINE int fill(const TaskContext& c, MatRef A, VecRef b, int r) const {
    int n = 0;
    ((n += detail::fillPostureRow(c, Bodies, kp, kd, weight, A, b, r + n)), ...);
    return n;
  }
};

}  // namespace spwbc::wbc
