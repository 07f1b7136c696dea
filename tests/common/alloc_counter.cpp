// Counting global operator new/delete, linked into every test binary.
// The no-heap tests read spwbc::test::allocationCount() before and after a hot path.
#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>

namespace spwbc::test {
namespace {
std::atomic<long> g_allocations{0};
}
long allocationCount() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace spwbc::test

void* operator new(std::size_t n) {
  spwbc::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  spwbc::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  spwbc::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  spwbc::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
