// Shared by the dynamics blocks (ManipulatorDynamics, ForwardDynamics, InverseDynamics,
// ManipulatorEnergy; docs/diagram-format.md#45-robotics): the robot, refused at compile time when
// it carries no inertial parameters, its Dynamics, and the size check of their n x 1 joint inputs.
#pragma once

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "blocks/robotics/robot/dynamics.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/block.hpp"
#include "engine/params.hpp"

namespace blockrun::blocks {

// The block's `robot` (parsed once through robot_cache). Refused, at the parameter, unless some
// joint gives its link a positive mass or a non-zero inertia (docs/diagram-format.md#5-robots): with none, B(q) is
// zero and no dynamics can be computed.
std::shared_ptr<const robot::Robot> dynamics_robot(const Params& params, const std::string& name = "robot");

// B(q) and h(q, qd) shared by the dynamics blocks of one program that evaluate the same robot at
// the same q and qd (the same output ports: the same buffers of the program's arena), so that a
// computed-torque controller whose model is the plant's (ManipulatorDynamics and ForwardDynamics
// of one robot) computes them once per evaluation: the first block to run at some (q, qd)
// computes them, the others find q and qd the same bit for bit and take its numbers, which are
// the ones they would have computed (Dynamics::inertia_and_effects depends on q and qd alone).
// Keyed by the model (cached_robot's pointer, kept alive here), the q and the qd buffers'
// addresses, so two programs (two arenas) never share one.
class SharedDynamics {
 public:
  explicit SharedDynamics(std::shared_ptr<const robot::Robot> model);
  // Computes B(q) and h(q, qd) (n values each of q and qd) unless they are already at these.
  void at(const double* q, const double* qd) {
    if (valid_ && same_bits(q, last_.data()) && same_bits(qd, last_.data() + n_)) return;
    compute(q, qd);
  }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::VectorXd& h() const { return h_; }
  void invalidate() { valid_ = false; }
  long computations() const { return computations_; }  // for tests

 private:
  // The n values of a and b are the same bit for bit (-0 is not 0; a nan is its own bits).
  bool same_bits(const double* a, const double* b) const {
    for (int i = 0; i < n_; ++i) {
      std::uint64_t x, y;
      std::memcpy(&x, a + i, sizeof x);
      std::memcpy(&y, b + i, sizeof y);
      if (x != y) return false;
    }
    return true;
  }
  void compute(const double* q, const double* qd);
  std::shared_ptr<const robot::Robot> model_;
  robot::Dynamics dyn_;
  int n_;
  Eigen::MatrixXd B_;
  Eigen::VectorXd h_;
  std::vector<double> last_;  // q, then qd
  bool valid_ = false;
  long computations_ = 0;
};
std::shared_ptr<SharedDynamics> shared_dynamics(const std::shared_ptr<const robot::Robot>& model, const double* q_buffer,
                                                const double* qd_buffer);

// The base of the dynamics blocks: the robot of parameter `robot` (dynamics_robot), its
// Dynamics and its joint count n.
class DynamicsBlock : public Block {
 protected:
  explicit DynamicsBlock(const Params& params);
  // Refuses inputs 0, 1, ... (named `inputs`) unless each is n x 1:
  //   "qd is 3x1 but robot 'planar2' has 2 joints".
  void expect_joint_inputs(SizeContext& sizes, std::initializer_list<const char*> inputs) const;
  // For a block that takes B(q) and h(q, qd) at its inputs 0 (q) and 1 (qd): obtains, in
  // initialize(), the SharedDynamics of its robot and those inputs' buffers.
  void share_dynamics();
  std::shared_ptr<SharedDynamics> shared_;

  std::shared_ptr<const robot::Robot> robot_;
  robot::Dynamics dyn_;
  int n_;
};

}  // namespace blockrun::blocks
