// Counting allocation functions, linked into every test binary: the no-heap tests read
// spwbc::test::allocationCount() before and after a hot path.
//
// Counted: global operator new (all forms) and the C allocation functions malloc, calloc, realloc,
// aligned_alloc, posix_memalign and memalign, which this object defines for the whole executable
// (glibc lets an executable interpose them; they forward to glibc's __libc_* implementations).
// Under AddressSanitizer, which owns malloc and operator new, every allocation of its allocator
// (the same set) is counted by the allocation hook it calls (__sanitizer_install_malloc_and_free_hooks)
// and nothing is replaced here.
// Eigen allocates with std::malloc, so a heap allocation inside code compiled without Eigen's
// assertions (the Release-built controllers of spwbc_reference_controllers) is counted too.
#include "alloc_counter.hpp"

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)  // GCC
#define SPWBC_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // Clang
#define SPWBC_ASAN 1
#endif
#endif
#ifndef SPWBC_ASAN
#define SPWBC_ASAN 0
#endif
#define SPWBC_COUNT_MALLOC (!SPWBC_ASAN)

#if SPWBC_ASAN
#include <sanitizer/allocator_interface.h>
#endif

#if SPWBC_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}
#endif

namespace spwbc::test {
namespace {
std::atomic<long> g_allocations{0};
inline void count() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace
long allocationCount() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace spwbc::test

#if SPWBC_COUNT_MALLOC
extern "C" {
void* malloc(std::size_t n) {
  spwbc::test::count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  spwbc::test::count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  spwbc::test::count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  spwbc::test::count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  spwbc::test::count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t n) {
  spwbc::test::count();
  *p = __libc_memalign(alignment, n);
  return *p ? 0 : 12;  // ENOMEM
}
}
#endif

#if SPWBC_ASAN
namespace {
void countAllocation(const volatile void*, std::size_t) { spwbc::test::count(); }
void ignoreFree(const volatile void*) {}
// installed before main (static initialisation of the test binary)
[[maybe_unused]] const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(countAllocation, ignoreFree);
}  // namespace
#else
// operator new: counted by the malloc above.
void* operator new(std::size_t n) {
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif
