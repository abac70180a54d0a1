#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// TransportDelay (in -> out), docs/diagram-format.md#48-simulinks-common-blocks: y(t) = u(t - tau_d), `initial` while t - tau_d is before
// the first record. The input is recorded at every hit (every grid time at the base rate) into a
// ring of ceil(tau_d/T) + 2 records sized before the run, and u(t - tau_d) is the linear
// interpolation of the two records around it: with d = tau_d/T = n + f (n whole, 0 <= f < 1), at
// hit j, y_j = (1 - f) u_{j-n} + f u_{j-n-1}. tau_d >= T (T = dt at the base rate), so only past
// records are read: not direct feedthrough. A d within 1e-9 (relative) of a whole number is taken
// as that number, so that tau_d = 0.3 with dt = 0.1 is exactly three steps.
// Without a sample_time under a continuous solver it is continuous-rate (docs/diagram-format.md#48-simulinks-common-blocks): the records
// are still made at every grid time, and at a time t of the solver's (t_k <= t <= t_{k+1}) the
// output is the same interpolation at grid position q = k + (t - t_k)/dt - d, a line between
// the records floor(q) and floor(q) + 1 (at most record k, made before the integration).
class TransportDelay final : public Block {
 public:
  static BlockInfo info();
  explicit TransportDelay(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step&) override;
  void update(const Step&) override;
  int discrete_state_size() const override;
  void save_state(double* to) const override;
  void restore_state(const double* from) override;
  void start(RunSetup& setup) override;

 private:
  void output_at(const Step& step);  // the continuous form

  double delay_;
  Eigen::MatrixXd initial_;
  Eigen::MatrixXd initial_full_;  // initial, expanded to the output's size
  long whole_ = 1;                // n
  double fraction_ = 0;           // f
  Eigen::MatrixXd ring_;          // count x (n + 2): record j in column j mod (n + 2)
  long hits_ = 0;                 // the records made so far: the current hit's index j
  double t_start_ = 0, dt_ = 0;   // the grid, for the continuous form
  // The continuous form's own clock, in grid steps: record j was made at step j + k_shift_ of
  // the run's time, counting only the steps at which the block ran (inside an enabled subsystem
  // it may be reset, or held for a while), and the step of the latest record.
  long k_shift_ = 0;
  long last_record_k_ = 0;
};

}  // namespace blockrun::blocks
