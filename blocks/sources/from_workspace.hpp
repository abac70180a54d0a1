#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// FromWorkspace (-> out), docs/diagram-format.md#41-sources. Samples (t_i, v_i), i = 0..n-1, t increasing, from a
// CSV `file` (header row of names, first column time) or from inline `time` + `data` (one row
// per sample) or a MAT-file (`file` *.mat: `variable`, a [t, u] matrix or Simulink's structure
// with time, read through engine/io/matfile.hpp). The output is the selected `columns` as a column vector:
//   t < t_0:               v_0                                    (before the first sample)
//   t_i <= t < t_{i+1}:    linear: v_i + (t - t_i)/(t_{i+1} - t_i) * (v_{i+1} - v_i)
//                          zoh:    v_i   (the last sample at or before t)
//   t == t_{n-1}:          v_{n-1}
//   t > t_{n-1}:           hold: v_{n-1};  zero: 0;
//                          extrapolate: the line through the last two samples (linear only;
//                          with zoh, or a single sample, it holds)
// Two samples at one time t_i = t_{i+1} are a jump, as in Simulink's From Workspace: the first is
// the value just before t_i (the segment before ends at it), the second the value at t_i and after
// (the rules above, with "the last sample at or before t", pick the second); data that ends in a
// jump holds after it, also with extrapolate. Three samples at one time are refused.
// The interval is found with a cursor that moves forward (amortised O(1) per step), falling back
// to a binary search when t goes back or jumps far ahead.
class FromWorkspace final : public Block {
 public:
  static BlockInfo info();
  explicit FromWorkspace(const Params& params);

  void infer_sizes(SizeContext& sizes) override;
  void initialize() override;
  void output(const Step& step) override;
  // docs/diagram-format.md#events (zoh only): the earliest sample time after t.
  double next_time_event(double t) const override;
  const char* time_event_name() const override { return "sample"; }

 private:
  enum class AfterFinal { Hold, Extrapolate, Zero };
  void read_csv(const Params& params);
  void read_mat(const Params& params);
  void read_inline(const Params& params);
  // The index i of the last sample with t_i <= t (t >= t_0 and t < t_{n-1} assumed).
  std::size_t interval(double t);  // the last i with t_i <= t, moving the cursor
  [[gnu::noinline]] std::size_t search(double t);

  std::vector<double> times_;
  Eigen::MatrixXd values_;  // one column per sample: values_.col(i) is v_i
  bool zoh_ = false;
  bool starts_with_jump_ = false;  // t_0 == t_1
  bool ends_with_jump_ = false;    // t_{n-2} == t_{n-1}
  AfterFinal after_final_ = AfterFinal::Hold;
  std::size_t cursor_ = 0;
};

}  // namespace blockrun::blocks
