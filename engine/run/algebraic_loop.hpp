// Solving an algebraic loop (docs/diagram-format.md#algebraic-loops): at every evaluation of the
// loop's LoopCut (engine/compile/loops.hpp) -- phase 1 at grid times, every solver evaluation in
// continuous time, every event pass -- Newton's method on loop(v) - v = 0 for the cut signals v,
// from the last solution, with a finite-difference Jacobian, to |residual| <= 1e-12 * max(1, |v|)
// (infinity norm). Everything is sized here, before the run: a solve allocates nothing.
#pragma once

#include <Eigen/Dense>
#include <utility>
#include <vector>

#include "engine/compile/loops.hpp"
#include "engine/compile/program.hpp"

namespace blockrun {

class LoopNewton final : public LoopCut::Solver {
 public:
  static constexpr int kMaxIterations = 50;

  // The loop whose LoopCut is program.blocks()[position].
  LoopNewton(Program& program, int position);
  void initialize() override {}
  void solve(const Step& step) override;
  // Evaluations of the loop's blocks since the run began (each runs every block's output once).
  long evaluations() const { return evaluations_; }

 private:
  // The loop's blocks' outputs at the guesses, and loop(v) into `values`.
  void evaluate(const Step& step, Eigen::VectorXd& values);
  [[noreturn]] void fail(const Step& step, const std::string& why) const;

  LoopCut& cut_;
  std::vector<Block*> blocks_;                          // in evaluation order
  std::vector<std::pair<const double*, int>> fed_by_;   // per cut: its source's values, how many
  Eigen::Map<Eigen::VectorXd> v_;                       // the guesses (the LoopCut's outputs)
  Eigen::VectorXd loop_v_, perturbed_, residual_, step_;
  Eigen::MatrixXd jacobian_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Where where_;
  long evaluations_ = 0;
};

// Gives every LoopCut of the program its LoopNewton (the Simulator does, once).
void attach_loop_solvers(Program& program);

}  // namespace blockrun
