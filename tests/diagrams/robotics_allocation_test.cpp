// The robotics blocks allocate nothing per step. operator new and (on glibc without
// AddressSanitizer) malloc are counted by tests/support/allocation_counter.hpp, included here once
// for diagram_tests. The shipped diagrams are compiled and run once; then every block's output()
// runs in execution order for 1000 more steps, and the allocations made inside the robotics blocks
// are counted.
#include <gtest/gtest.h>

#include <set>

#include "robotics_diagram_support.hpp"
#include "tests/support/allocation_counter.hpp"

using namespace robotics_diagrams;

namespace {

// Runs the diagrams once, then their blocks' outputs for 1000 more steps, and counts the
// allocations inside the blocks of the `counted` types.
void expect_no_allocation(const std::set<std::string>& counted, std::initializer_list<const char*> diagrams) {
  for (const char* name : diagrams) {
    DiagramRun run = run_diagram(name);
    ASSERT_TRUE(run.result.completed) << name;
    auto& blocks = const_cast<blockrun::Program&>(run.sim->program()).blocks();
    for (int pass = 0; pass < 2; ++pass) {  // pass 0 warms up; pass 1 counts
      for (long k = 0; k < 1000; ++k) {
        const blockrun::Step step{k, k * 0.001};
        for (auto& b : blocks) {
          if (b.block->is_sink()) continue;
          if (pass == 1 && counted.count(b.type) > 0) {
            ASSERT_EQ(allocation_counter::count_in([&] { b.block->output(step); }), 0)
                << name << ": block " << b.path << " (" << b.type << ")";
          } else {
            b.block->output(step);
          }
        }
      }
    }
  }
}

}  // namespace

TEST(RoboticsAllocation, NoBlockOfTheShippedDiagramsAllocatesPerStep) {
  expect_no_allocation({"DirectKinematics", "JacobianSubsystem", "NullSpaceSubsystem", "Manipulability"},
                       {"scara/jacobian_inverse.json", "scara/jacobian_transpose.json", "scara/pseudo_inverse_wrist_high.json",
                        "lecture/planar3_manipulability.json", "lecture/forward_kinematics_arm4.json"});
}

// ForwardDynamics' positive-definiteness test once copied B's Cholesky factor on every call.
TEST(RoboticsAllocation, NoDynamicsBlockAllocatesPerStep) {
  expect_no_allocation({"ForwardDynamics", "ManipulatorDynamics", "InverseDynamics"},
                       {"dynamics/computed_torque.json", "dynamics/computed_torque_continuous.json"});
}
