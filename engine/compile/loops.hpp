// Algebraic loops solved (docs/diagram-format.md#algebraic-loops): with simulation.algebraic_loops
// "solve" the sort (sort.cpp) takes each strongly connected set of direct-feedthrough paths as
// one unit, cut here at the inputs its blocks read from each other; after the arena is in place
// an engine-made LoopCut block is placed before the loop's blocks in the order. Its outputs are the
// guesses v that the cut inputs read, its inputs the signals that feed them; the run library gives
// it the Newton solve of loop(v) - v = 0 (engine/run/algebraic_loop.hpp) as its output().
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/block.hpp"
#include "engine/compile/flat_diagram.hpp"

namespace blockrun {

class Program;

// One loop, in flat block indices (before allocate) or program positions (after).
struct AlgebraicLoop {
  std::vector<int> blocks;                 // in the order they are evaluated: each cut block first
  std::vector<std::pair<int, int>> cuts;   // (block, input): inputs that read the guess v
};

// The strongly connected components of the graph (successors[u]: u's edges), each listed in
// increasing index, components of one vertex included (Tarjan's algorithm, iterative).
std::vector<std::vector<int>> strongly_connected_components(const std::vector<std::vector<int>>& successors);

// Cuts the loop made of `members` (flat blocks, increasing, strongly connected by feedthrough
// inputs): the first member in listing order has its feedthrough inputs from the loop cut, the
// others follow in feedthrough order, and wherever that stalls the next member in listing order is
// cut the same way (docs/semantics.md#algebraic-loops).
AlgebraicLoop cut_loop(const FlatDiagram& diagram, const std::vector<int>& members);

// The engine-made block before a solved loop's blocks: output j is the guess for cut j, input j
// the signal the cut input was fed by. What its output() does is given by the run library.
class LoopCut final : public Block {
 public:
  // The Newton solve (engine/run/algebraic_loop.hpp).
  class Solver {
   public:
    virtual ~Solver() = default;
    virtual void initialize() = 0;
    virtual void solve(const Step& step) = 0;
  };

  LoopCut(const Params& params, AlgebraicLoop loop, std::string description);
  void infer_sizes(SizeContext&) override {}
  void initialize() override;
  void output(const Step& step) override { solver_->solve(step); }

  // The loop, in program positions (the cut blocks' inputs now read this block's outputs).
  const AlgebraicLoop& loop() const { return loop_; }
  // "a -> b -> a solved at a.in2".
  const std::string& description() const { return description_; }
  void attach(std::unique_ptr<Solver> solver) { solver_ = std::move(solver); }
  bool attached() const { return solver_ != nullptr; }
  // The guesses, cut after cut.
  std::vector<double>& guesses() { return guesses_; }

 private:
  friend void place_loop_cuts(Program& program, std::vector<AlgebraicLoop> loops);
  AlgebraicLoop loop_;
  std::string description_;
  std::vector<double> guesses_;
  std::unique_ptr<Solver> solver_;
};

// After allocate: a LoopCut before each loop's blocks (given in program positions), the cut
// inputs bound to its outputs, the indices of the blocks after it moved on by one, and
// Program::notes() told of each loop. Refuses a loop whose blocks run at different rates.
void place_loop_cuts(Program& program, std::vector<AlgebraicLoop> loops);

}  // namespace blockrun
