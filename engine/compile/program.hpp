// Compiling: a Model to a Program, everything decided before the first step (architecture:
// load, compile, run). A Program is the flat, sorted, sized diagram with every buffer in place.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/block.hpp"
#include "engine/load/diagram.hpp"
#include "engine/registry.hpp"
#include "engine/small_vector.hpp"
#include "engine/solvers/solver.hpp"

namespace blockrun {

struct FlatDiagram;
struct AlgebraicLoop;
class Program;
struct CompileOptions {
  // `--set NAME=VALUE`: values for the top-level diagram's parameters (JSON).
  std::vector<std::pair<std::string, Json>> overrides;
  // Adds an override from the text of `--set NAME=VALUE`: VALUE is JSON (K=500, q0=[0,0,0.5,0]),
  // or else kept as a string, an expression (K=2*pi) or a word (method=trapezoidal). Refuses text
  // without NAME= and a number that is not finite (K=1e999).
  void set(std::string_view assignment);
  // `--t-final T`: replaces simulation.t_final.
  std::optional<double> t_final;
  // `--seed S`: replaces simulation.seed.
  std::optional<std::uint64_t> seed;
  // Input points of a linearization or a trim, "BLOCK[.PORT]" (engine/compile/input_points.hpp):
  // a perturbation added to each of those signals, zero unless an analysis sets it.
  std::vector<std::string> input_points;
  // Input points an operating-point file names (its "inputs", docs/diagram-format.md#operating-points),
  // each with where the file names it (a refusal points there); one also among input_points is that point.
  std::vector<std::pair<std::string, Where>> file_input_points;
};

// One block of the flat diagram, in execution order.
struct ProgramBlock {
  std::unique_ptr<Block> block;
  std::string path;         // "jac/inv"
  std::string type;
  long period_steps = 1;    // p = period / dt
  long offset_steps = 0;    // o = offset / dt
  bool continuous_rate = false;  // recomputed at the solver's times (docs/diagram-format.md#31-continuous-time)
  int state_offset = 0;     // its continuous state in Program::continuous_state()
  int state_size = 0;
  // For each input: the source block (index into Program::blocks) and its output port (up to
  // three kept in place: no allocation for most blocks).
  SmallVector<std::pair<int, int>, 3> sources;
  // A block of a solved algebraic loop (docs/diagram-format.md#algebraic-loops): its output() is
  // called by the loop's LoopCut (engine/compile/loops.hpp), placed before it, not by phase 1.
  bool solved_in_loop = false;

  // Where the block is written (its parameters keep it).
  const Where& where() const { return block->params().where(); }
};

// An enabled subsystem (docs/diagram-format.md#48-simulinks-common-blocks, engine/compile/enabled.hpp): the blocks [begin, end) of the execution
// order, its EnableGate at begin, and the continuous states [state_begin, state_end) they hold.
struct ProgramGroup {
  int begin = 0, end = 0;
  int parent = -1;  // the enclosing enabled subsystem (index into Program::groups), or -1
  bool reset = false;
  int state_begin = 0, state_end = 0;
  // A triggered subsystem (FlatGroup::trigger): its gate is a TriggerGate.
  std::optional<Crossing> trigger;
};

class Program {
 public:
  double dt() const { return dt_; }
  double t_start() const { return t_start_; }
  double t_final() const { return t_final_; }
  long steps() const { return steps_; }  // N: the run has steps 0..N
  std::uint64_t seed() const { return seed_; }  // the run's seed for random sources
  double time(long k) const { return t_start_ + static_cast<double>(k) * dt_; }

  const std::vector<ProgramBlock>& blocks() const { return blocks_; }
  std::vector<ProgramBlock>& blocks() { return blocks_; }
  // The enabled subsystems, in execution order (an enclosing one before those it holds).
  const std::vector<ProgramGroup>& groups() const { return groups_; }
  std::vector<double>& arena() { return arena_; }
  // The solver ("discrete" when the diagram has no continuous state) and its tolerances.
  const SolverOptions& solver() const { return solver_; }
  // Events are located (docs/diagram-format.md#events): ode45 or cvode with zero_crossing.
  bool locates_events() const { return locates_events_; }
  long max_consecutive_events() const { return max_consecutive_events_; }
  // Why `auto` chose the solver it did ("auto: 'x' (Integrator) has continuous state"), or ""
  // when the diagram names its solver.
  const std::string& solver_choice() const { return solver_choice_; }
  // The solver as --check prints it: "ode45 (auto: ...; rtol 1e-06, atol 1e-08, max_step 0.1;
  // events located), 2 continuous states" ("zero_crossing off" when it is).
  std::string solver_description() const;
  // Every continuous state, block after block, and the derivatives beside it.
  std::vector<double>& continuous_state() { return continuous_state_; }
  const std::vector<double>& continuous_state() const { return continuous_state_; }
  std::vector<double>& state_derivatives() { return state_derivatives_; }
  const std::string& name() const { return name_; }
  const std::string& file() const { return file_; }

  // The execution order, one line per block, with its rate (when not every step, or when it is
  // continuous-rate), its continuous states and its outputs' sizes, then each input's source:
  // "3. jac/inv (Product), every 2 steps from step 0, out 2x1: in1 <- jac/J.J, in2 <- v.out"
  std::vector<std::string> execution_order() const;
  const ProgramBlock* find(const std::string& path) const;
  // What compiling decided that the user should know, one line each, for stderr: "algebraic loop
  // a -> b -> a solved at a.in2 (Newton)" (docs/diagram-format.md#algebraic-loops).
  const std::vector<std::string>& notes() const { return notes_; }

  // Re-sets a compiled program's parameters, t_final and seed to what compile(diagram, registry,
  // options) would give, without compiling again (`diagram` and `registry`: those it was compiled
  // from): only the blocks whose resolved parameters changed are constructed again, each bound to
  // the buffers of the one it replaces. Refuses (Error, naming the block), leaving the program as
  // it was, values that change a signal's size, a block's ports, state or sample time: those need
  // compile(). Returns the positions (in execution order) of the blocks replaced; a Simulator
  // running the program must be told (Simulator::set_parameters does both).
  std::vector<int> set_parameters(const Diagram& diagram, const Registry& registry, const CompileOptions& options);

 private:
  friend Program compile(const Diagram&, const Registry&, const CompileOptions&);
  friend void allocate(FlatDiagram&, const std::vector<int>&, Program&);
  friend void assign_rates(FlatDiagram&, const SimulationSettings&, Program&);
  friend void place_loop_cuts(Program&, std::vector<AlgebraicLoop>);
  std::string name_;
  std::string file_;
  double dt_ = 0, t_start_ = 0, t_final_ = 0;
  long steps_ = 0;
  std::uint64_t seed_ = 0;
  // The top-level values (--set, set_parameters) the blocks were last resolved with, and the
  // diagram and registry: set_parameters resolves again only the blocks that name a value that
  // changed.
  std::map<std::string, Json> overrides_;
  const Diagram* resolved_from_ = nullptr;
  const Registry* resolved_with_ = nullptr;
  std::vector<ProgramBlock> blocks_;
  std::vector<int> position_of_flat_;  // flatten's block i is blocks_[position_of_flat_[i]]
  std::vector<ProgramGroup> groups_;
  std::vector<double> arena_;  // every output's values
  std::vector<double> continuous_state_, state_derivatives_;
  SolverOptions solver_;
  std::string solver_choice_;
  bool locates_events_ = false;
  long max_consecutive_events_ = 1000;
  std::vector<std::string> notes_;
};

// Flattens subsystems, resolves parameters, propagates sizes, sorts by feedthrough (refusing
// algebraic loops), works out sample hits and allocates every buffer.
Program compile(const Diagram& diagram, const Registry& registry, const CompileOptions& options = {});

}  // namespace blockrun
