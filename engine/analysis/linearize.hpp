// Linearization (docs/diagram-format.md#linearization-and-trim): the model of how small changes
// of the input points' values move a diagram's states and its output points around an operating
// point, x' = A x + B u, y = C x + D u (continuous states), or x_{k+1} = A x_k + B u_k,
// y_k = C x_k + D u_k (discrete states of one period), by central differences of evaluations
// that leave the run as it was (Simulator::evaluate, Simulator::evaluate_discrete).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/compile/input_points.hpp"
#include "engine/load/diagram.hpp"
#include "engine/registry.hpp"
#include "engine/run/simulator.hpp"

namespace blockrun {

// Where a linearization or a trim starts: the initial states (default), the states the run
// reaches at grid time `at`, those of an operating-point file (`op_file`, its inputs held at their
// signals), or those a hook sets after begin(). At most one of at and op_file.
struct OperatingPointChoice {
  std::optional<double> at;
  // op.json (blockrun --save-op, trim --out): its time, its states, and its "inputs" added at
  // those signals (docs/diagram-format.md#operating-points).
  std::optional<std::string> op_file;
  // Called once the simulator is begun at step 0, instead of running to `at`: sets the states
  // (continuous, in Program::continuous_state(), and discrete) and the input points' du.
  std::function<void(Simulator&)> set;
};

// A diagram compiled with its input points, positioned at an operating point, evaluated as
// f(x, u) and g(x, u) with u the input points' perturbations and y the output points' values.
class PointModel {
 public:
  // Compiles `diagram` with `inputs` as input points (added to options.input_points), refusing
  // unknown points, a diagram that mixes continuous and discrete states (naming one block of each
  // kind) and discrete blocks of different sample times (naming two); with discrete states, an
  // operating point that is no sample hit of them.
  PointModel(const Diagram& diagram, const Registry& registry, CompileOptions options, const std::vector<std::string>& inputs,
             const std::vector<std::string>& outputs, const OperatingPointChoice& point);
  ~PointModel();

  int state_count() const { return static_cast<int>(x0_.size()); }
  int input_count() const { return static_cast<int>(u0_.size()); }
  int output_count() const { return static_cast<int>(output_sizes_total_); }
  const Eigen::VectorXd& x0() const { return x0_; }
  const Eigen::VectorXd& u0() const { return u0_; }  // the input points' du at the operating point
  double t() const { return t_; }
  // The states are discrete, of one period: sample_time() > 0 is that period (T, seconds);
  // evaluate's xdot is then x_{k+1}. Continuous states (or none): 0.
  bool discrete() const { return sample_time_ > 0; }
  double sample_time() const { return sample_time_; }
  // An operating-point file's inputs that are not among the input points, held at their values:
  // "BLOCK.PORT" and the values (trim writes them back into its op.json).
  const std::vector<std::pair<std::string, std::vector<double>>>& held_inputs() const { return held_inputs_; }
  // x' (or x_{k+1}) and y at (x, u); nothing changes in the simulator.
  void evaluate(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& xdot, Eigen::VectorXd& y);

  // "<block path>[i]" per state (1-based i), "BLOCK.PORT[i]" per input and output element.
  const std::vector<std::string>& state_names() const { return state_names_; }
  const std::vector<std::string>& input_names() const { return input_names_; }
  const std::vector<std::string>& output_names() const { return output_names_; }
  // Per state: the dotted path of its block and the element (0-based).
  const std::vector<std::pair<std::string, int>>& state_owners() const { return state_owners_; }
  // The input points and output points, in the order given.
  const std::vector<SignalPoint>& input_points() const { return input_points_; }
  const std::vector<SignalPoint>& output_points() const { return output_points_; }
  Simulator& simulator() { return *simulator_; }

 private:
  std::unique_ptr<Simulator> simulator_;
  long k_ = 0;
  double t_ = 0;
  Eigen::VectorXd x0_, u0_;
  std::vector<SignalPoint> input_points_, output_points_;
  std::vector<InputPoint*> input_blocks_;
  std::vector<std::pair<const double*, int>> output_signals_;
  std::size_t output_sizes_total_ = 0;
  std::vector<std::string> state_names_, input_names_, output_names_;
  std::vector<std::pair<std::string, int>> state_owners_;
  double sample_time_ = 0;
  std::vector<int> discrete_blocks_;  // discrete: the blocks whose states x is, in execution order
  std::vector<std::pair<std::string, std::vector<double>>> held_inputs_;
};

struct LinearModel {
  Eigen::MatrixXd A, B, C, D;
  double sample_time = 0;  // 0: continuous (x' = A x + B u); T: x_{k+1} = A x_k + B u_k
  double t = 0;            // the operating point's time
  std::vector<std::string> states, inputs, outputs;
};

// A, B, C, D at the model's operating point by central differences, step h_j = eps^(1/3) *
// max(1, |v_j|) per variable: exact to rounding on linear diagrams. Discrete models too (then
// sample_time is the states' period).
LinearModel linearize(PointModel& model);

// The model as JSON: {"A": [[...]], "B", "C", "D", "sample_time", "states", "inputs", "outputs", "t"}.
Json linear_model_json(const LinearModel& model);

}  // namespace blockrun
