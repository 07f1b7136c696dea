#pragma once
// Percentiles of measured samples (tick times, latencies) for the summaries of the examples and
// benchmarks: nearest rank, on a copy (summary code: it allocates).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace spwbc::examples {

/// The p-quantile of x (0 ≤ p ≤ 1; p = 1 is the maximum), nearest rank; 0 for no samples.
template <class T>
T percentile(std::vector<T> x, double p) {
  if (x.empty()) return T(0);
  const std::size_t k = std::min(x.size() - 1, std::size_t(p * double(x.size() - 1) + 0.5));
  std::nth_element(x.begin(), x.begin() + long(k), x.end());
  return x[k];
}

}  // namespace spwbc::examples
