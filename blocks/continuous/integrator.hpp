#pragma once

#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// Integrator (in -> out), continuous (docs/diagram-format.md#47-continuous): x' = u, y = x, x(t_start)
// = initial. With limits: x_0 must lie inside them; a component on a limit with u pushing
// outwards has x' = 0; after each step of the solver the state is clamped into the limits (under
// zero crossing the limits are located instead: modes free / on lower / on upper).
// Not direct feedthrough from `in`, so it breaks algebraic loops. Size: as DiscreteIntegrator's.
// Reset, external initial condition and state port (docs/diagram-format.md#events): `reset`
// adds an input tested at every major time (a located event under zero crossing, the grid times
// otherwise); `initial_source: "external"` an input x0 read at t_start and at every reset;
// `state_port` an output `state` (a state output: the state before any reset at that instant).
// `out` is direct feedthrough from `reset` and `x0`.
class Integrator final : public Block {
 public:
  static BlockInfo info();
  explicit Integrator(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  int continuous_state_size() const override { return static_cast<int>(output_size(0).count()); }
  void initialize() override;
  void output(const Step& step) override;
  void derivatives(const Step& step) override;
  bool project_state() override;
  void state_output(int port, Signal out) override;
  std::string absent_port_hint(bool input, const std::string& port) const override;

  int zero_crossing_count() const override;
  void zero_crossings(const Step& step, double* g) const override;
  Crossing zero_crossing_direction(int i) const override;
  std::string zero_crossing_name(int i) const override;
  EventKind zero_crossing_kind(int i) const override;
  bool refresh_modes(const Step& step) override;

 private:
  enum class Reset { None, Rising, Falling, Either, Level };
  enum class Mode : signed char { Free, OnLower, OnUpper };  // a component under zero crossing
  // One zero-crossing function: the reset input's element, or a limit's (x - upper, x - lower, u).
  struct Function {
    enum Kind : unsigned char { ResetInput, Upper, Lower, Rate } kind;
    int element;
  };

  // At a major time: x0 read where due, the reset input tested against its last major value.
  void major_time(const Step& step);
  double x0_of(Eigen::Index i) const;  // the external x0 (clamped into the limits)
  double reset_of(Eigen::Index i) const { return in(reset_in_).data()[in(reset_in_).size() == 1 ? 0 : i]; }
  void build_functions() const;

  Eigen::MatrixXd initial_, lower_, upper_;  // as given (limits: -inf / inf when absent)
  bool limited_ = false;
  Reset reset_ = Reset::None;
  bool external_ = false;
  int reset_in_ = -1, x0_in_ = -1, state_out_ = -1;
  Eigen::VectorXd lo_, hi_;  // expanded to the state's size in initialize()
  std::vector<CrossingWatch> last_reset_;  // the reset input at the last major time
  std::vector<char> held_;      // level reset: the element is held (reset input non-zero)
  std::vector<Mode> modes_;     // under zero crossing with limits
  bool tested_ = false;         // the reset input was seen at a major time (none before t_start's)
  bool read_x0_ = false;        // x0 is due at the next major time (t_start, or initialised again)
  std::vector<std::string> reset_names_;  // "reset", "reset(2)": what a tested reset reports
  mutable std::vector<Function> functions_;  // under zero crossing (zero_crossing_count)
};

}  // namespace blockrun::blocks
