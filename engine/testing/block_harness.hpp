// Runs one block on its own, for unit tests of its equations: parameters from JSON, input sizes
// given, inputs set by hand, the format's phases called one by one.
#pragma once

#include <memory>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"
#include "engine/compile/parameter_scope.hpp"

namespace blockrun {

struct HarnessOptions {
  double period = 1.0;                   // the block's T
  double dt = 0.0;                       // the base step, for t_k = k*dt (0: the period)
  const ParameterScope* scope = nullptr;  // for "$name" parameters
  // The definitions a Definition parameter may name, as a diagram holds them: section -> name ->
  // an inline object or a file's path ({"robots": {"arm": robot_json}}). Read and checked as a
  // diagram's are.
  Json definitions = Json::object();
};

class BlockHarness {
 public:
  // `period` is the block's T; `dt` the base step (for t_k = k*dt).
  BlockHarness(const Registry& registry, const std::string& type, const Json& params,
               std::vector<Size> input_sizes, double period = 1.0, double dt = 0.0,
               const ParameterScope* scope = nullptr);
  // The same with definitions, e.g. for a robotics block:
  //   BlockHarness h(registry, "DirectKinematics", {{"robot", "arm"}}, {{2, 1}},
  //                  {.definitions = {{"robots", {{"arm", robot_json}}}}});
  BlockHarness(const Registry& registry, const std::string& type, const Json& params,
               std::vector<Size> input_sizes, const HarnessOptions& options);

  void set_input(int i, const Eigen::MatrixXd& value);
  // Phase 1 at the current step, returning output 0.
  Eigen::MatrixXd output();
  // Phase 3 at the current step, then moves to the next step.
  void update();
  // Phases 1, 2 and 3, then the next step; returns output 0 as phase 1 computed it.
  Eigen::MatrixXd step();
  Eigen::MatrixXd out(int i = 0) const;
  // Continuous state (a block that declared it): x, set by hand or by initialize; x' at time t.
  const Eigen::VectorXd& state() const { return state_; }
  void set_state(const Eigen::VectorXd& x);
  Eigen::VectorXd derivatives(double t = 0);
  Size output_size(int i = 0) const { return output_sizes_[i]; }
  long k() const { return k_; }
  Block& block() { return *block_; }

 private:
  Step current() const { return {k_, k_ * dt_}; }
  std::unique_ptr<Block> block_;
  std::vector<Eigen::MatrixXd> inputs_;
  std::vector<Eigen::MatrixXd> outputs_;
  std::vector<Size> output_sizes_;
  Eigen::VectorXd state_, derivative_;
  long k_ = 0;
  double dt_ = 1.0;
};

}  // namespace blockrun
