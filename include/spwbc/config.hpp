#pragma once
/// @file config.hpp
/// Common types of spwbc. Everything is fixed-size double precision Eigen; no header of spwbc
/// allocates on the heap, throws or uses RTTI.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

/// Forces inlining of the small spatial-algebra kernels (they sit in the innermost loops).
#if defined(__GNUC__) || defined(__clang__)
#define SPWBC_INLINE inline __attribute__((always_inline))
#else
#define SPWBC_INLINE inline
#endif
/// Keeps a size-independent function out of line: compiled once per translation unit, not once per
/// caller (the WBC's task bodies, called once per tick from every contact mode's problem).
#if defined(__GNUC__) || defined(__clang__)
#define SPWBC_NOINLINE __attribute__((noinline))
#else
#define SPWBC_NOINLINE
#endif
/// The small spatial kernels (motion/force actions, cross products, inertia products) are
/// force-inlined into the per-body steps (docs/benchmarks.md: code size); -DSPWBC_KERNEL_INLINE=inline
/// leaves the choice to the compiler.
#ifndef SPWBC_KERNEL_INLINE
#define SPWBC_KERNEL_INLINE SPWBC_INLINE
#endif

namespace spwbc {

using Scalar = double;
template <int R, int C>
using Mat = Eigen::Matrix<Scalar, R, C>;
template <int N>
using Vec = Eigen::Matrix<Scalar, N, 1>;

using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
using Quaternion = Eigen::Quaternion<Scalar>;  // storage (x, y, z, w)

/// Reference frame in which a Jacobian or a velocity is expressed (as Pinocchio's ReferenceFrame).
enum class ReferenceFrame {
  Local,               ///< body frame: [omega; v] of the frame origin, in frame axes
  World,               ///< spatial velocity at the world origin, in world axes
  LocalWorldAligned,   ///< [omega; d/dt p] of the frame origin, in world axes
};

/// s = sin t, c = cos t in one call where the C library has one (glibc's sincos gives the same
/// values as its sin and cos: they share the kernels), else two calls. Used once per revolute
/// joint per forward pass.
SPWBC_INLINE void sinCos(Scalar t, Scalar& s, Scalar& c) {
#if defined(__GLIBC__) && defined(__USE_GNU)
  ::sincos(t, &s, &c);
#else
  s = std::sin(t);
  c = std::cos(t);
#endif
}

constexpr const char* to_string(ReferenceFrame f) {
  switch (f) {
    case ReferenceFrame::Local: return "Local";
    case ReferenceFrame::World: return "World";
    case ReferenceFrame::LocalWorldAligned: return "LocalWorldAligned";
  }
  return "unknown";
}

}  // namespace spwbc
