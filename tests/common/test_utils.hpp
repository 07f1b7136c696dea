#pragma once
// Shared helpers for spwbc tests: fixed-seed RNG, worst-error tracking that prints its result,
// and central finite differences.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace spwbc::test {

inline constexpr unsigned kSeed = 20250101u;

/// Tracks the worst (largest) error over many samples and prints it when destroyed, so every
/// randomized test reports its worst case in the ctest log.
class WorstError {
 public:
  explicit WorstError(std::string what) : what_(std::move(what)) {}
  ~WorstError() {
    std::printf("[ worst    ] %-48s %.3e (over %d samples)\n", what_.c_str(), worst_, n_);
    ::testing::Test::RecordProperty(what_, std::to_string(worst_));
  }
  void add(double e) {
    ++n_;
    if (!(e <= worst_)) worst_ = e;  // NaN becomes the worst error
  }
  double value() const { return worst_; }

 private:
  std::string what_;
  double worst_ = 0.0;
  int n_ = 0;
};

/// Relative error ||a-b|| / max(1, ||b||) (Frobenius for matrices).
template <class A, class B>
double relError(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

}  // namespace spwbc::test
