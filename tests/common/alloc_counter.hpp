#pragma once
// No-heap proof used by every `nomalloc` test: Eigen's runtime malloc check
// (EIGEN_RUNTIME_NO_MALLOC is defined for all tests) plus counting allocation functions (global
// operator new and malloc / calloc / realloc / aligned allocation, alloc_counter.cpp).
#include <Eigen/Core>

#include <atomic>

namespace spwbc::test {

/// Number of heap allocations (operator new or the C allocation functions) since program start
/// (all threads).
long allocationCount();

/// RAII scope: forbids Eigen heap allocation and counts heap allocations inside it.
class NoMallocScope {
 public:
  NoMallocScope() : start_(allocationCount()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMallocScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMallocScope(const NoMallocScope&) = delete;
  NoMallocScope& operator=(const NoMallocScope&) = delete;
  /// Heap allocations made since the scope opened.
  long allocations() const { return allocationCount() - start_; }

 private:
  long start_;
};

}  // namespace spwbc::test
