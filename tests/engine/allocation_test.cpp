// The step loop allocates nothing after the first step (architecture: everything is sized before
// the run). This file replaces the global operator new / delete with counting versions (and, on
// glibc without sanitizers, malloc itself, since Eigen allocates with malloc), for the whole
// engine_tests program; the counters only ever go up, so other tests are not disturbed.
#include <atomic>
#include <cstdlib>
#include <new>

#include "engine_helpers.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define BLOCKRUN_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace blockrun::testing {
namespace {

TEST(Allocation, CountersSeeAllocations) {
  const long before = g_allocations.load();
  auto* p = new std::vector<double>(100);
  delete p;
  EXPECT_GE(g_allocations.load() - before, 2);
#ifdef BLOCKRUN_COUNT_MALLOC
  const long m = g_allocations.load();
  Eigen::MatrixXd big(50, 50);  // Eigen allocates with malloc
  big.setZero();
  EXPECT_GE(g_allocations.load() - m, 1);
#endif
}

// FromWorkspace -> Product(matrix "/*", inv(A)*u) -> Gain -> Sum <- UnitDelay; Sum ->
// DiscreteIntegrator -> ToWorkspace; the matrix A logged too (row by row).
std::string busy_diagram(bool multirate) {
  return diagram(
      std::string(R"(
    {"name": "u", "type": "FromWorkspace", "params": {"time": [0, 0.5, 1], "data": [[1, 0], [2, 1], [0, 3]]}},
    {"name": "A", "type": "Constant", "params": {"value": [[2, 1], [1, 3]]}},
    {"name": "solve", "type": "Product", "params": {"ops": "/*", "multiplication": "matrix"}},
    {"name": "g", "type": "Gain", "params": {"gain": 0.5}},
    {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
    {"name": "d", "type": "UnitDelay", "params": {"initial": [0, 0]})") +
          (multirate ? R"(, "sample_time": [0.003, 0.001])" : "") + R"(},
    {"name": "i", "type": "DiscreteIntegrator", "params": {"initial": [0, 0], "upper": 10})" +
          (multirate ? R"(, "sample_time": 0.002)" : "") + R"(},
    {"name": "ilog", "type": "ToWorkspace"},
    {"name": "Alog", "type": "ToWorkspace", "params": {"decimation": 3}})",
      R"({"from": "u", "to": "solve.in2"}, {"from": "A", "to": ["solve.in1", "Alog"]}, {"from": "solve", "to": "g"},
         {"from": "g", "to": "e.in1"}, {"from": "d", "to": "e.in2"}, {"from": "e", "to": ["d", "i"]},
         {"from": "i", "to": "ilog"})",
      R"({"dt": 0.001, "t_final": 1})");
}

struct Counts {
  long at_first = -1;  // at the first progress call with k >= 1
  long at_last = -1;   // at k == N
  long first_k = -1;
};

Counts run_counting(Simulator& sim, RunOptions options) {
  static Counts counts;  // the callback touches only this: no capture, no allocation
  counts = Counts{};
  options.progress = [](long k, long n) {
    if (k >= 1 && counts.at_first < 0) {
      counts.at_first = g_allocations.load();
      counts.first_k = k;
    }
    if (k == n) counts.at_last = g_allocations.load();
  };
  const RunResult r = sim.run(options);
  EXPECT_TRUE(r.completed);
  return counts;
}

void expect_no_allocation(bool multirate, bool to_file) {
  SCOPED_TRACE(std::string(multirate ? "multi-rate" : "base rate") + (to_file ? ", with an out dir" : ", in memory"));
  Simulator sim(compile_text(busy_diagram(multirate)));
  TempDir dir;
  RunOptions options;
  if (to_file) options.out_dir = dir.path();
  const Counts c = run_counting(sim, options);
  ASSERT_GE(c.at_first, 0) << "progress was never called with k >= 1";
  ASSERT_GE(c.at_last, 0) << "progress was never called with k == N";
  EXPECT_LE(c.first_k, 10);
  EXPECT_EQ(c.at_last - c.at_first, 0) << "allocations between step " << c.first_k << " and the last step";
  // The run computed something: the integrator moved and the logs have every row.
  const Eigen::MatrixXd m = sim.log("ilog");
  EXPECT_EQ(m.rows(), 1001);
  EXPECT_GT(m(1000, 1), 0.0);
  EXPECT_EQ(sim.log("Alog").rows(), 334);
  // A second run of the same Simulator is as quiet.
  const Counts again = run_counting(sim, options);
  EXPECT_EQ(again.at_last - again.at_first, 0);
}

TEST(Allocation, NoneInTheStepLoopInMemory) { expect_no_allocation(false, false); }
TEST(Allocation, NoneInTheStepLoopWithOutDir) { expect_no_allocation(false, true); }
TEST(Allocation, NoneInTheStepLoopMultiRateInMemory) { expect_no_allocation(true, false); }
TEST(Allocation, NoneInTheStepLoopMultiRateWithOutDir) { expect_no_allocation(true, true); }

}  // namespace
}  // namespace blockrun::testing
