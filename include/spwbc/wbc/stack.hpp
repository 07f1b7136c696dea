#pragma once
/// @file stack.hpp
/// A task stack is a type list of priority levels, each a type list of tasks (wbc/tasks.hpp):
///
///   using Stack = TaskStack<TaskLevel<FloatingBaseDynamics, ContactNoSlip, LoopAcceleration,
///                                     ActuatorTorqueLimits, FrictionPyramid>,
///                           TaskLevel<PassiveZeroTorque, FrameTask<kPelvis>>,
///                           TaskLevel<OpenContactTracking, ContactWrenchTracking, LoopForceMinimisation>>;
///
/// Level i is the i-th priority of the HQP (eq. 11). For a problem P (one contact mode of one
/// formulation) the level's equality / inequality row counts are the sums of its tasks' rows<P>,
/// so every mode gets an HQP of its own fixed size: TaskStack::Hqp<P>.
#include <array>
#include <tuple>
#include <utility>

#include "spwbc/qp/hqp.hpp"
#include "spwbc/wbc/tasks.hpp"

namespace spwbc::wbc {

namespace detail {
template <class T>
constexpr bool taskNeedsCom() {
  if constexpr (requires { T::needs_com; }) return T::needs_com;
  return false;
}
}  // namespace detail

template <class... Ts>
struct TaskLevel {
  static_assert((WbcTask<Ts> && ...),
                "every task of a TaskLevel needs `static constexpr TaskType type`, `template <class P> static "
                "constexpr int rows` and a `fill` (wbc/tasks.hpp)");
  using Tasks = std::tuple<Ts...>;
  static constexpr int N = int(sizeof...(Ts));
  template <class P>
  static constexpr bool rows_ok = ((Ts::template rows<P> >= 0) && ...);
  template <class P>
  static constexpr int eq_rows = [] {
    static_assert(rows_ok<P>, "a task of the stack declares a negative number of rows for this mode");
    return (0 + ... + (Ts::type == TaskType::Equality ? Ts::template rows<P> : 0));
  }();
  template <class P>
  static constexpr int in_rows = (0 + ... + (Ts::type == TaskType::Inequality ? Ts::template rows<P> : 0));
  static constexpr bool has_bounds = (false || ... || (Ts::type == TaskType::Bounds));
  static constexpr bool needs_com = (false || ... || detail::taskNeedsCom<Ts>());
};

template <class... Levels>
struct TaskStack {
  static constexpr int NL = int(sizeof...(Levels));
  static_assert(NL >= 1, "a task stack needs at least one level");
  /// All tasks, level by level (the controller owns one instance of each).
  using Tasks = decltype(std::tuple_cat(std::declval<typename Levels::Tasks>()...));
  template <int l>
  using LevelAt = std::tuple_element_t<std::size_t(l), std::tuple<Levels...>>;
  /// Index in Tasks of level l's first task.
  static constexpr std::array<int, std::size_t(NL)> first = [] {
    std::array<int, std::size_t(NL)> r{};
    const int n[] = {Levels::N...};
    int s = 0;
    for (int i = 0; i < NL; ++i) {
      r[std::size_t(i)] = s;
      s += n[i];
    }
    return r;
  }();
  static constexpr bool needs_com = (false || ... || Levels::needs_com);
  static_assert([] {
    const bool b[] = {Levels::has_bounds...};
    for (int i = 1; i < NL; ++i)
      if (b[i]) return false;
    return true;
  }(), "variable bounds (FrictionPyramid) are hard at every level of the HQP: put them at level 0");

  template <class P>
  using Hqp = qp::Hqp<P::NX, qp::Level<Levels::template eq_rows<P>, Levels::template in_rows<P>>...>;
};

}  // namespace spwbc::wbc

namespace spwbc::wbc {

/// The prioritised task stack of the paper's Table I for a robot whose floating body is frame
/// BodyFrame, with optional extra level-2 tasks (e.g. an arm posture):
///   level 0  floating-base dynamics (eqs. 12-13), non-slipping contacts (eq. 17), loop
///            accelerations (eq. 6, FD only), actuator torque limits (eq. 16), friction pyramids (eq. 15)
///   level 1  zero passive torque (eq. 14), body motion (eq. 18)
///   level 2  open-contact (swing) motion, contact wrench tracking (eq. 19), loop-force minimisation
template <int BodyFrame, class... Level2Extra>
using TableIStack =
    TaskStack<TaskLevel<FloatingBaseDynamics, ContactNoSlip, LoopAcceleration, ActuatorTorqueLimits, FrictionPyramid>,
              TaskLevel<PassiveZeroTorque, FrameTask<BodyFrame>>,
              TaskLevel<OpenContactTracking, ContactWrenchTracking, LoopForceMinimisation, Level2Extra...>>;

}  // namespace spwbc::wbc
