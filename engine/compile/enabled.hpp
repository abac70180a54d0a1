// Enabled subsystems (docs/diagram-format.md#48-simulinks-common-blocks): a Subsystem with `enable: true` becomes, in the flat diagram, a
// group of consecutive blocks in the execution order, opened by an EnableGate (the subsystem's
// `enable` port) and closed by one HeldOutport per Outport. The step loop tests the gate once per
// step and skips the whole group while it is closed (engine/run/simulator.cpp), so the blocks inside
// run none of their phases, their states are frozen, and the HeldOutports keep the outputs of the
// last enabled step (zeros before the first). Neither is in the registry: the engine makes them.
#pragma once

#include <algorithm>

#include "engine/block.hpp"

namespace blockrun {

// The subsystem's `enable` input (direct feedthrough, any size): open while any element is > 0
// (Simulink's rule for a vector enable; NaN is not > 0). No outputs: the simulator reads it.
class EnableGate final : public Block {
 public:
  explicit EnableGate(const Params& params) : Block(params) { add_input("enable"); }
  void infer_sizes(SizeContext&) override {}
  // Under zero crossing each element of enable is a function, so the subsystem is enabled and
  // disabled at located times (docs/diagram-format.md#events).
  int zero_crossing_count() const override { return static_cast<int>(input_size(0).count()); }
  void zero_crossings(const Step&, double* g) const override {
    const ConstSignal e = in(0);
    for (Eigen::Index i = 0; i < e.size(); ++i) g[i] = e.data()[i];
  }
  std::string zero_crossing_name(int i) const override {
    return input_size(0).count() == 1 ? "enable" : "enable(" + std::to_string(i + 1) + ")";
  }
  bool open() const {
    const ConstSignal e = in(0);
    const double* v = e.data();
    for (Eigen::Index i = 0, n = e.size(); i < n; ++i)
      if (v[i] > 0) return true;
    return false;
  }
};

// A triggered subsystem's gate (docs/diagram-format.md#events): input `trigger` (a scalar), and
// `enable` too for an enabled and triggered subsystem. The simulator asks `fired` at each major
// time (the subsystem's hits, and each located event): whether the trigger crossed in the
// subsystem's direction since the last time it asked (and enable > 0). Under zero crossing the
// trigger is one zero-crossing function, so a continuous trigger's crossing is located.
class TriggerGate final : public Block {
 public:
  TriggerGate(const Params& params, Crossing direction, bool with_enable) : Block(params), direction_(direction) {
    add_input("trigger");
    if (with_enable) add_input("enable");
  }
  void infer_sizes(SizeContext& sizes) override {
    if (sizes.input(0).count() != 1)
      throw sizes.input_error(0, "is " + sizes.input(0).str() + ", but a trigger is a scalar",
                              "pick one element with a Selector, or combine them with a MinMax");
  }
  void initialize() override { trigger_.forget(); }
  // Tests the trigger at a major time, and remembers the value for the next test; a firing is
  // an event (DIR/events.csv: "trigger rising").
  bool fired(const Step& step) {
    const int change = trigger_.see(in(0)(0), step.at_event);
    if (!watched(direction_, change) || !enabled()) return false;
    report_event(step, EventKind::Trigger, "trigger", direction_of(change));
    return true;
  }
  Crossing direction() const { return direction_; }
  bool enabled() const {
    if (input_count() < 2) return true;
    const ConstSignal e = in(1);
    for (Eigen::Index i = 0; i < e.size(); ++i)
      if (e.data()[i] > 0) return true;
    return false;
  }
  int zero_crossing_count() const override { return 1; }
  void zero_crossings(const Step&, double* g) const override { g[0] = in(0)(0); }
  Crossing zero_crossing_direction(int) const override { return direction_; }
  std::string zero_crossing_name(int) const override { return "trigger"; }
  EventKind zero_crossing_kind(int) const override { return EventKind::Trigger; }
  // docs/diagram-format.md#operating-points: the trigger as its last test left it (CrossingWatch).
  int discrete_state_size() const override { return CrossingWatch::kSavedSize; }
  void save_state(double* to) const override { trigger_.save(to); }
  void restore_state(const double* from) override { trigger_.restore(from); }

 private:
  Crossing direction_;
  CrossingWatch trigger_;  // nothing to compare with before the first test: no event at t_start
};

// One output of an enabled subsystem: a copy of what feeds its Outport inside, made only while
// the subsystem runs, so that outside it holds.
class HeldOutport final : public Block {
 public:
  explicit HeldOutport(const Params& params) : Block(params) {
    add_input("in");
    add_output("out");
  }
  void infer_sizes(SizeContext& sizes) override { sizes.set_output(0, sizes.input(0)); }
  void output(const Step&) override { out(0) = in(0); }
  // docs/diagram-format.md#operating-points: the output it holds while the subsystem does not run.
  int discrete_state_size() const override { return static_cast<int>(output_size(0).count()); }
  void save_state(double* to) const override {
    const double* y = BlockAccess::output_data(*this, 0);
    std::copy_n(y, output_size(0).count(), to);
  }
  void restore_state(const double* from) override { std::copy_n(from, output_size(0).count(), out(0).data()); }
};

}  // namespace blockrun
