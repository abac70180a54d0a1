// The per-step calls never touch the heap once their objects are set up. This test program
// interposes glibc's malloc family (Eigen allocates with std::malloc, operator new ends there too)
// and counts, with tests/support/allocation_counter.hpp; each call is run with engine-style Map
// outputs.
#include <gtest/gtest.h>

#include "engine/signal.hpp"
#include "tests/blocks/robotics/robot/robot_test_support.hpp"
// Only the malloc family is interposed here (operator new is the library's and ends in malloc),
// aligned_alloc and posix_memalign included; under AddressSanitizer nothing is, and the tests skip.
#define BLOCKRUN_ALLOCATION_COUNTER_MALLOC_ONLY
#define BLOCKRUN_ALLOCATION_COUNTER_MEMALIGN
#include "tests/support/allocation_counter.hpp"

namespace blockrun::robot {
namespace {

TEST(NoAllocation, TheCounterCounts) {
  BLOCKRUN_SKIP_UNLESS_COUNTING_MALLOC();
  const long before = allocation_counter::total();
  Eigen::VectorXd v = Eigen::VectorXd::Random(100);
  volatile double sink = v.sum();
  (void)sink;
  EXPECT_GT(allocation_counter::total() - before, 0);
}

TEST(NoAllocation, PerStepCallsWithEngineSignals) {
  BLOCKRUN_SKIP_UNLESS_COUNTING_MALLOC();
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

    const long before = allocation_counter::total();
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
    EXPECT_EQ(allocation_counter::total() - before, 0) << robot.name;
  }
}

}  // namespace
}  // namespace blockrun::robot
