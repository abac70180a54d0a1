// The robotics blocks allocate nothing per step. This file replaces the global operator new /
// delete of the diagram_tests program with counting ones and, on glibc without AddressSanitizer,
// interposes malloc / calloc / realloc as well (Eigen allocates with std::malloc). The shipped
// diagrams are compiled and run once; then every block's output() runs in execution order for
// 1000 more steps, and the allocations made inside the robotics blocks are counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <set>

#include "robotics_diagram_support.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void note_allocation() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

void* operator new(std::size_t n) {
  note_allocation();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  note_allocation();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) noexcept {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  note_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  note_allocation();
  return __libc_realloc(p, n);
}
}
#endif

using namespace robotics_diagrams;

TEST(RoboticsAllocation, NoBlockOfTheShippedDiagramsAllocatesPerStep) {
  const std::set<std::string> robotics = {"DirectKinematics", "JacobianSubsystem", "NullSpaceSubsystem", "Manipulability"};
  for (const char* name : {"scara/jacobian_inverse.json", "scara/jacobian_transpose.json",
                           "scara/pseudo_inverse_wrist_high.json", "lecture/planar3_manipulability.json",
                           "lecture/forward_kinematics_arm4.json"}) {
    DiagramRun run = run_diagram(name);
    ASSERT_TRUE(run.result.completed) << name;
    auto& blocks = const_cast<blockrun::Program&>(run.sim->program()).blocks();
    for (int pass = 0; pass < 2; ++pass) {  // pass 0 warms up; pass 1 counts
      for (long k = 0; k < 1000; ++k) {
        const blockrun::Step step{k, k * 0.001};
        for (auto& b : blocks) {
          if (b.block->is_sink()) continue;
          const bool count = pass == 1 && robotics.count(b.type) > 0;
          allocations = 0;
          counting = count;
          b.block->output(step);
          counting = false;
          if (count) ASSERT_EQ(allocations.load(), 0) << name << ": block " << b.path << " (" << b.type << ")";
        }
      }
    }
  }
}
