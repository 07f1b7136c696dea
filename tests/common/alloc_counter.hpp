#pragma once
// No-heap proof used by every `nomalloc` test: Eigen's runtime malloc check
// (EIGEN_RUNTIME_NO_MALLOC is defined for all tests) plus a counting global operator new.
#include <Eigen/Core>

#include <atomic>

namespace spwbc::test {

/// Number of global operator new calls since program start (all threads).
long allocationCount();

/// RAII scope: forbids Eigen heap allocation and counts operator new calls inside it.
class NoMallocScope {
 public:
  NoMallocScope() : start_(allocationCount()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMallocScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMallocScope(const NoMallocScope&) = delete;
  NoMallocScope& operator=(const NoMallocScope&) = delete;
  /// operator new calls made since the scope opened.
  long allocations() const { return allocationCount() - start_; }

 private:
  long start_;
};

}  // namespace spwbc::test
