#pragma once
// Storage types of the QP layer. `Dyn == false` (the default everywhere) gives fixed-size Eigen
// matrices whose sizes are the template parameters: no heap, ever. `Dyn == true` gives
// Eigen::MatrixXd / VectorXd of the same sizes, allocated once in the constructor; it exists to
// measure the fixed-vs-dynamic ratio with the very same algorithm (benchmarks/bench_qp.cpp).
// All algorithms work on runtime-sized blocks of these full-capacity objects, so neither
// variant resizes (and hence allocates) inside solve().
#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace spwbc::qp {

template <int R, int C, bool Dyn>
using Mat = std::conditional_t<Dyn, Eigen::MatrixXd, Eigen::Matrix<double, R, C>>;
template <int R, bool Dyn>
using Vec = std::conditional_t<Dyn, Eigen::VectorXd, Eigen::Matrix<double, R, 1>>;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

namespace detail {
/// Allocates a dynamic object to its capacity (no-op for fixed-size objects).
template <class M>
void allocate(M& m, Eigen::Index rows, Eigen::Index cols) {
  if constexpr (M::RowsAtCompileTime == Eigen::Dynamic || M::ColsAtCompileTime == Eigen::Dynamic) {
    m.resize(rows, cols);
  }
}
template <class V>
void allocate(V& v, Eigen::Index size) {
  if constexpr (V::SizeAtCompileTime == Eigen::Dynamic) v.resize(size);
}
/// Sets every coefficient of a (fixed or dynamic) plain matrix without instantiating an Eigen
/// assignment kernel for its size.
template <class M>
void fillValue(M& m, double v) {
  std::fill_n(m.data(), m.size(), v);
}

/// allocate() to the capacity, then fillValue(): the constructors' one step per workspace.
template <class M>
void allocateFilled(M& m, double v, Eigen::Index rows, Eigen::Index cols) {
  allocate(m, rows, cols);
  fillValue(m, v);
}
template <class V>
void allocateFilled(V& v, double value, Eigen::Index size) {
  allocate(v, size);
  fillValue(v, value);
}

// ---- size-independent views used by the algorithm kernels (compiled once, for all sizes).
// The templated classes own fixed-size (or capacity-sized dynamic) storage and hand the kernels
// raw views of it; the kernels wrap them in Eigen::Map, which never allocates.
using MatMap = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using VecMap = Eigen::Map<Eigen::VectorXd>;

/// Column-major matrix view: data, full rows/cols of the storage, outer stride.
struct MatView {
  double* data = nullptr;
  int rows = 0, cols = 0, stride = 1;
  MatMap map() const { return MatMap(data, rows, cols, Eigen::OuterStride<>(stride)); }
};
template <class M>
MatView viewOf(M& m) {
  return {m.data(), static_cast<int>(m.rows()), static_cast<int>(m.cols()),
          m.rows() > 0 ? static_cast<int>(m.rows()) : 1};
}
inline VecMap vmap(double* p, int n) { return VecMap(p, n); }
}  // namespace detail

/// Side of an inequality row or a variable bound in a working set.
enum class Side : std::int8_t { Inactive = 0, Lower = 1, Upper = -1 };

}  // namespace spwbc::qp
