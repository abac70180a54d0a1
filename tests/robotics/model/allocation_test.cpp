// The per-step calls never touch the heap once their objects are set up. This test program
// interposes glibc's malloc family (Eigen allocates with std::malloc, operator new ends there too)
// and counts; each call is run with engine-style Map outputs.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "engine/signal.hpp"
#include "model_test_support.hpp"

// AddressSanitizer owns malloc: there the interposition is left out and the tests are skipped.
#if defined(__SANITIZE_ADDRESS__)
#define BLOCKRUN_COUNTS_MALLOC 0
#else
#define BLOCKRUN_COUNTS_MALLOC 1
#endif

namespace {
std::atomic<long> allocations{0};
}

#define SKIP_WITHOUT_MALLOC_COUNTING() \
  if (!BLOCKRUN_COUNTS_MALLOC) GTEST_SKIP() << "malloc counting is off under AddressSanitizer"

#if BLOCKRUN_COUNTS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}


extern "C" {
void* malloc(std::size_t size) {
  ++allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  ++allocations;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  ++allocations;
  *p = __libc_memalign(alignment, size);
  return *p ? 0 : 12;  // ENOMEM
}
}
#endif

namespace blockrun::robot {
namespace {

TEST(NoAllocation, TheCounterCounts) {
  SKIP_WITHOUT_MALLOC_COUNTING();
  const long before = allocations.load();
  Eigen::VectorXd v = Eigen::VectorXd::Random(100);
  volatile double sink = v.sum();
  (void)sink;
  EXPECT_GT(allocations.load() - before, 0);
}

TEST(NoAllocation, PerStepCallsWithEngineSignals) {
  SKIP_WITHOUT_MALLOC_COUNTING();
  for (const auto& [robot, names] : std::vector<std::pair<Robot, std::vector<std::string>>>{
           {testing::shipped_robot("scara"), {"x", "y", "z", "phi"}},
           {testing::shipped_robot("arm4"), {"x", "y", "z"}},
           {testing::modified_dh_arm(), {"x", "z"}}}) {
    Kinematics kin(robot, task_from_names(names));
    const int n = kin.dof(), m = kin.task_size();
    JacobianInverse pinv(m, n), dls(m, n, 0.1), geometric_pinv(6, n);
    NullSpace limits(testing::shipped_robot("scara"), Objective::JointLimits, 1.0);
    NullSpace manip(robot, Objective::Manipulability, 1.0, task_from_names(names));

    // The engine's arena and its Map views.
    std::vector<double> arena(n + m + 2 * m * n + 2 * 6 * n + 16 + n + 4, 0.0);
    double* at = arena.data();
    const auto take = [&](int rows, int cols) {
      Signal s(at, rows, cols);
      at += rows * cols;
      return s;
    };
    Signal q = take(n, 1), x = take(m, 1), J = take(m, n), Jpinv = take(n, m), Jg = take(6, n),
           Jgpinv = take(n, 6), T = take(4, 4), qdot0 = take(n, 1), q_scara = take(4, 1);
    ConstSignal q_in(q.data(), n, 1), J_in(J.data(), m, n), Jpinv_in(Jpinv.data(), n, m),
        q_scara_in(q_scara.data(), 4, 1);
    std::mt19937 rng(5);
    q = testing::random_configuration(robot, rng);
    q_scara = Eigen::Vector4d(0.2, -0.4, 0.5, 0.1);

    const long before = allocations.load();
    for (int step = 0; step < 10; ++step) {
      kin.update(q_in);
      kin.task(x);
      T = kin.pose().matrix();
      kin.jacobian(J);
      kin.geometric_jacobian(Jg);
      pinv.compute(J_in, Jpinv);
      dls.compute(J_in, Jpinv);
      geometric_pinv.compute(Jg, Jgpinv);
      volatile double w = kin.manipulability();
      (void)w;
      manip.compute(q_in, J_in, Jpinv_in, qdot0);
      limits.compute(q_scara_in, J_in, Jpinv_in, qdot0);  // every arm here has 4 joints
    }
    EXPECT_EQ(allocations.load() - before, 0) << robot.name;
  }
}

}  // namespace
}  // namespace blockrun::robot
