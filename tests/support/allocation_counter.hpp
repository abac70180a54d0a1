// Counts heap allocations in a test program, for the "allocates nothing per step" tests.
//
// INCLUDE THIS FROM EXACTLY ONE SOURCE FILE OF EACH TEST PROGRAM. It does not only declare, it
// defines: the program's replacements of the replaceable global allocation functions (operator
// new / new[] and their deletes) and, where glibc lets an executable interpose them, the program's
// own malloc / calloc / realloc (forwarding to __libc_malloc & co.). A program holds one definition
// of each, so a second including file fails to link ("multiple definition of operator new"). The
// test programs are one per folder (tests/CMakeLists.txt); blocks_tests, diagram_tests,
// engine_tests, robot_model_tests and dynamics_tests each include it from one file.
//
// Both kinds are counted because Eigen allocates with std::malloc, not operator new. malloc is
// counted only on glibc and not under AddressSanitizer or ThreadSanitizer (they own malloc):
// BLOCKRUN_COUNTS_MALLOC says which (1 or 0), and a test that needs it starts with
// BLOCKRUN_SKIP_UNLESS_COUNTING_MALLOC(). Where both are counted, one operator new counts twice
// (itself and the malloc it calls): compare counts with zero or "more than", not exactly.
//
// Under ThreadSanitizer nothing is counted (BLOCKRUN_COUNTS_NEW is 0 too): clang links its runtime
// whole, and that defines every operator new and delete, so a second definition fails to link
// (and clang 14's runtime does not call __sanitizer_install_malloc_and_free_hooks' hooks). The
// count stays 0 there: a "nothing per step" test passes, TSan watching it for races only; a test
// that the counter sees allocations starts with BLOCKRUN_SKIP_UNLESS_COUNTING_NEW().
//
// The count only ever goes up, from every thread (an atomic): read it before and after with
// allocation_counter::total(), or count the allocations of one call with
// allocation_counter::count_in(f).
//
// Options, #define'd before the include:
//   BLOCKRUN_ALLOCATION_COUNTER_MALLOC_ONLY  leave operator new / delete to the standard library
//     (its operator new ends in malloc, so it is still counted where malloc is). Under
//     AddressSanitizer such a program replaces nothing and keeps ASan's own new / delete.
//   BLOCKRUN_ALLOCATION_COUNTER_ALIGNED_NEW  also replace (and count) the std::align_val_t forms.
//   BLOCKRUN_ALLOCATION_COUNTER_MEMALIGN     also interpose (and count) aligned_alloc and
//     posix_memalign, where malloc is interposed.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

// ThreadSanitizer: gcc says __SANITIZE_THREAD__, clang __has_feature(thread_sanitizer).
#if defined(__SANITIZE_THREAD__)
#define BLOCKRUN_ALLOCATION_COUNTER_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define BLOCKRUN_ALLOCATION_COUNTER_TSAN 1
#endif
#endif
#ifndef BLOCKRUN_ALLOCATION_COUNTER_TSAN
#define BLOCKRUN_ALLOCATION_COUNTER_TSAN 0
#endif

// BLOCKRUN_SANITIZE: the sanitizer builds (CMake defines it; clang has no __SANITIZE_ADDRESS__).
#if defined(__GLIBC__) && !defined(BLOCKRUN_SANITIZE) && !defined(__SANITIZE_ADDRESS__) && !BLOCKRUN_ALLOCATION_COUNTER_TSAN
#define BLOCKRUN_COUNTS_MALLOC 1
#else
#define BLOCKRUN_COUNTS_MALLOC 0
#endif
#if BLOCKRUN_ALLOCATION_COUNTER_TSAN
#define BLOCKRUN_COUNTS_NEW 0
#else
#define BLOCKRUN_COUNTS_NEW 1
#endif

#define BLOCKRUN_SKIP_UNLESS_COUNTING_MALLOC() \
  if (!BLOCKRUN_COUNTS_MALLOC)                 \
  GTEST_SKIP() << "malloc counting needs glibc and no AddressSanitizer or ThreadSanitizer"
#define BLOCKRUN_SKIP_UNLESS_COUNTING_NEW() \
  if (!BLOCKRUN_COUNTS_NEW)                 \
  GTEST_SKIP() << "no allocation counting under ThreadSanitizer"

#if defined(BLOCKRUN_ALLOCATION_COUNTER_MALLOC_ONLY) && defined(BLOCKRUN_ALLOCATION_COUNTER_ALIGNED_NEW)
#error "BLOCKRUN_ALLOCATION_COUNTER_ALIGNED_NEW replaces operator new, which MALLOC_ONLY leaves alone"
#endif

namespace allocation_counter {
namespace detail {
std::atomic<long> allocations{0};  // constant-initialised: safe before any static constructor
inline void note() noexcept { allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace detail

// The allocations counted since the program started.
long total() { return detail::allocations.load(); }

// The allocations counted while f() runs.
template <class F>
long count_in(F&& f) {
  const long before = total();
  f();
  return total() - before;
}
}  // namespace allocation_counter

#if !defined(BLOCKRUN_ALLOCATION_COUNTER_MALLOC_ONLY) && !BLOCKRUN_ALLOCATION_COUNTER_TSAN
void* operator new(std::size_t n) {
  allocation_counter::detail::note();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  allocation_counter::detail::note();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

#if defined(BLOCKRUN_ALLOCATION_COUNTER_ALIGNED_NEW) && !BLOCKRUN_ALLOCATION_COUNTER_TSAN
void* operator new(std::size_t n, std::align_val_t a) {
  allocation_counter::detail::note();
  const std::size_t align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif

#if BLOCKRUN_COUNTS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) noexcept {
  allocation_counter::detail::note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  allocation_counter::detail::note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  allocation_counter::detail::note();
  return __libc_realloc(p, n);
}
#ifdef BLOCKRUN_ALLOCATION_COUNTER_MEMALIGN
void* __libc_memalign(std::size_t, std::size_t);
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  allocation_counter::detail::note();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t n) noexcept {
  allocation_counter::detail::note();
  *p = __libc_memalign(alignment, n);
  return *p ? 0 : ENOMEM;
}
#endif
}
#endif
