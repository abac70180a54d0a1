// The block interface. A block type is one class: its constructor reads its parameters and
// declares its ports (which inputs are direct feedthrough), whether it has state and whether it
// records; `infer_sizes` says its output sizes from its input sizes; `output`, `record` and
// `update` are its equations, run in the three phases of a step (docs/diagram-format.md#3-time-and-execution-order).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/error.hpp"
#include "engine/params.hpp"
#include "engine/signal.hpp"
#include "engine/small_vector.hpp"

namespace blockrun {

class LogBook;
class Log;

// The step being run: k counts from 0 at t_start, t = t_start + k*dt. Inside an integration
// (phase 4, continuous time) t is the solver's time tau in [t_k, t_{k+1}].
struct Step {
  long k = 0;
  double t = 0;
  // Inside an integration under zero-crossing detection (Simulink's minor time step,
  // docs/diagram-format.md#events): a block with modes computes with the mode its last major
  // time left (refresh_modes), even where its zero-crossing functions changed sign since.
  bool keep_modes = false;
  // At an event located between grid times (t = t*, k the step whose interval holds it): the
  // outputs are recomputed there, then the solver restarts from t*.
  bool at_event = false;
  // At the solver's times inside phase 4 (with or without zero crossing): not a major time, so a
  // block that tests its inputs at major times (an Integrator's reset) does not test them here.
  bool integrating = false;
};

// Which sign changes a zero-crossing function watches (docs/diagram-format.md#events).
enum class Crossing : signed char { Falling = -1, Either = 0, Rising = 1 };

// A value watched for crossings from one major time to the next (docs/diagram-format.md#events),
// by the rule there (rising: from < 0 to >= 0 or from 0 to > 0; falling: from > 0 to <= 0 or from
// 0 to < 0), except that a value that a located event left exactly at 0 (the root finder stopped
// on it) does not cross again at the next grid time when it has left 0 on the side it
// came to: the signal crossed once. At a located event the rule holds as written (the root finder
// saw the sign change: a ball that bounced between two impacts with no grid time between crosses
// again), and so do values tested at grid times alone (-1, 0, 1 at three grid times are two
// rising crossings).
class CrossingWatch {
 public:
  // Nothing seen yet: the next value crosses nothing (no event at t_start).
  void forget() {
    known_ = false;
    arrived_ = 0;
  }
  // +1 if the value crossed rising from the last one remembered to `now`, -1 falling, 0 neither;
  // `located`: this major time is a located event (Step::at_event).
  int change(double now, bool located) const {
    if (!known_) return 0;
    const int d = (last_ < 0 && now >= 0) || (last_ == 0 && now > 0)   ? 1
                  : (last_ > 0 && now <= 0) || (last_ == 0 && now < 0) ? -1
                                                                        : 0;
    return !located && last_ == 0 && d == arrived_ ? 0 : d;
  }
  // Remembers `now` for the next look, with `d`, the change just seen (change's result, or 0),
  // and whether this major time is a located event (Step::at_event).
  void remember(double now, int d, bool located) {
    if (now != 0) arrived_ = 0;
    else if (d != 0) arrived_ = located ? static_cast<signed char>(d) : 0;
    else if (!(known_ && last_ == 0)) arrived_ = 0;
    last_ = now;
    known_ = true;
  }
  // change(now), then remember(now, it, located).
  int see(double now, bool located) {
    const int d = change(now, located);
    remember(now, d, located);
    return d;
  }
  double last() const { return last_; }
  // As an operating point keeps it (docs/diagram-format.md#operating-points): kSavedSize numbers.
  static constexpr int kSavedSize = 3;
  void save(double* to) const {
    to[0] = last_;
    to[1] = arrived_;
    to[2] = known_ ? 1.0 : 0.0;
  }
  void restore(const double* from) {
    last_ = from[0];
    arrived_ = static_cast<signed char>(from[1]);
    known_ = from[2] != 0;
  }

 private:
  double last_ = 0;
  signed char arrived_ = 0;  // +1 / -1: reached 0 by a rising / falling crossing
  bool known_ = false;
};

// Whether a change (CrossingWatch::change: +1, -1 or 0) is one a function watching `direction` sees.
inline bool watched(Crossing direction, int change) {
  return change != 0 && (direction == Crossing::Either || static_cast<int>(direction) == change);
}
inline Crossing direction_of(int change) { return change > 0 ? Crossing::Rising : Crossing::Falling; }

inline const char* crossing_name(Crossing direction) {
  return direction == Crossing::Rising ? "rising" : direction == Crossing::Falling ? "falling" : "either";
}

// What an event was, in DIR/events.csv's `event` column (docs/diagram-format.md#events).
enum class EventKind : unsigned char { Time, Crossing, Reset, Trigger };
inline const char* event_kind_name(EventKind kind) {
  switch (kind) {
    case EventKind::Time: return "time";
    case EventKind::Crossing: return "crossing";
    case EventKind::Reset: return "reset";
    case EventKind::Trigger: return "trigger";
  }
  return "";
}

class Block;

// Where a block reports the events it tests itself (at grid times, when nothing is located):
// implemented by the engine, which writes them to DIR/events.csv in time order.
class EventSink {
 public:
  virtual ~EventSink() = default;
  // `what`: text the block keeps for the run (a literal, or a member string), "reset".
  virtual void report(const Block& block, const Step& step, EventKind kind, const char* what, Crossing direction) = 0;
};

// Thrown by SizeContext::input when asked for an input whose size is not known yet. The engine
// asks a block for its sizes once all its inputs' sizes are known, except that, around a loop
// whose sizes wait on each other, it asks a block with state once before (engine/compile/sizes.hpp):
// such a block sets what it knows without its inputs (a vector `initial`) and returns when
// `input_known` says an input is not there yet. A block that asks anyway is asked again later.
struct SizeNotReady {};

// What a block sees while sizes are worked out (implemented by the engine).
class SizeContext {
 public:
  virtual ~SizeContext() = default;
  // The size of input i; throws SizeNotReady if it is not known yet (see above).
  virtual Size input(int i) const = 0;
  virtual bool input_known(int i) const = 0;
  // Sets output i's size (setting it again to the same size is allowed).
  virtual void set_output(int i, Size size) = 0;
  // "'xd.out'": where input i comes from, for messages.
  virtual std::string source_of(int i) const = 0;
  // An error naming the block and input i with its source and size.
  virtual Error input_error(int i, const std::string& message, const std::string& hint = {}) const = 0;
  // An error naming the block.
  virtual Error error(const std::string& message, const std::string& hint = {}) const = 0;

  // Refuses input i unless it has the expected size.
  void expect_input(int i, Size expected, std::string_view why = {}) const;
};

// How a sink writes its log under the out dir (docs/diagram-format.md#44-sinks): DIR/<name>.csv, streamed as the run
// goes, or DIR/<name>.mat, kept in memory and written when the run ends.
enum class LogFormat { Csv, Mat };

// Handed to a block before the run (`start`): where its logs go, how long the run is.
struct RunSetup {
  std::string log_name;                            // the block's path joined by dots
  std::optional<std::filesystem::path> out_dir;    // `--out DIR`, if any
  long steps = 0;                                  // N: the run has steps 0..N
  long hits = 0;                                   // how many times this block hits
  double dt = 0;
  double t_start = 0;
  std::uint64_t seed = 0;                          // the run's seed (simulation.seed, --seed)
  LogBook* logs = nullptr;
  bool keep_logs_in_memory = true;
  std::optional<LogFormat> log_format;             // `--format`: overrides every sink's own format
  bool pictures = true;  // false: sinks that draw (Scope, ArmAnimation) only log, even with an out dir
};

// Handed to a block after the run, also after a failure midway (the logs are still written).
struct RunEnd {
  bool completed = true;
  long last_step = 0;                              // the last step that ran phases 1 and 2
  std::optional<std::filesystem::path> out_dir;
  std::vector<std::filesystem::path>* files_written = nullptr;  // a block adds what it wrote
  // Slow work a block's finish hands on (a picture: a gnuplot run, the arm's GIF). The simulator
  // runs it after every block's finish, on all processors beside the other blocks' such work, and
  // returns when it is all done; an Error it throws counts as the block's. Without a simulator
  // (defer empty) `later` does the work at once.
  std::function<void(std::function<void()>)> defer;
  void later(std::function<void()> work) const {
    if (defer) defer(std::move(work));
    else work();
  }
};

struct PortDecl {
  std::string name;
  bool feedthrough = true;
  // An output that shows only the block's state (add_state_output).
  bool from_state = false;
};

// The parameter that sets how many inputs (or outputs) a block has, when one does (Sum's
// `signs`, Mux's `inputs`): a link to a port beyond them is refused naming it, with how to get
// one more (docs/diagram-format.md#links), rather than as a typo of another port's name.
// Both are texts the block keeps for the life of the program (string literals), so that
// declaring them costs a block nothing; the message reads the parameter's value when it is made.
struct PortCount {
  const char* parameter = nullptr;  // "signs"
  // How to add a port, said before "for a third input": "add a '+' or '-' to `signs`". Empty
  // for a count: "set `inputs` to 3".
  const char* one_more = "";
};

class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  // Output sizes from input sizes (and parameters); refusals throw Error through the context's
  // helpers. Called once every input's size is known (and, for a block with state inside a
  // loop, possibly once before: see SizeNotReady).
  virtual void infer_sizes(SizeContext& sizes) = 0;
  // Before step 0 (and before every new run): set x_0, and the outputs a block with state shows
  // before its first hit. Outputs are zero when this is called before step 0. A block with state
  // (discrete or continuous) inside an enabled subsystem with `on_enable: "reset"` is initialised
  // again during the run, each time the subsystem is enabled again: its outputs then hold their
  // last values, and the call must not allocate (every size is what it was the first time).
  virtual void initialize() {}
  // Phase 1: outputs at step k from the state x_k and the inputs at k. Not called on a block
  // without output ports (a sink's work is `record`, a stateful block's `update`).
  virtual void output(const Step&) {}
  // Phase 2 (sinks): record the inputs at k.
  virtual void record(const Step&) {}
  // A sink whose record at every hit is one row [t, values[0 .. count)] appended to `log`, and
  // nothing else (ToWorkspace with decimation 1 on a vector): asked after `start`, it lets the
  // step loop write the row into the log's memory itself, with no call, while the log is kept in
  // memory only and has room (Log::claim_row), and append it to the log itself otherwise (a log
  // on file, one past its memory set aside), `record` not called. No log: record.
  struct PlainRecord {
    Log* log = nullptr;
    const double* values = nullptr;
    Eigen::Index count = 0;
  };
  virtual PlainRecord plain_record() const { return {}; }
  // Phase 3 (blocks with state): x_{k+1} from x_k and the inputs at k.
  virtual void update(const Step&) {}
  // Optional, for speed: a plain function that does exactly what `output` (or `update`) does,
  // for the block's present sizes and parameters, with the tests of them made once when it is
  // chosen (a scalar Gain on four elements: the four products and nothing else). Asked after
  // `start`, before each run; the step loop (while every block runs at the base rate) and the
  // solver's evaluations then call it in place of the virtual call. nullptr (the default):
  // `output` and `update`.
  using StepFunction = void (*)(Block&, const Step&);
  virtual StepFunction output_function() const { return nullptr; }
  virtual StepFunction update_function() const { return nullptr; }
  // The discrete state as numbers, for operating points (docs/diagram-format.md#operating-points):
  // a block that keeps anything between steps (declare_state, a mode, a held value) says how many
  // numbers it is (from sizes and parameters alone, also before `initialize`; fixed for the run),
  // writes them between steps (`save_state`, before phase 1 of the step a restart begins at), takes
  // them back after `initialize` (`restore_state`), which must leave the block exactly as it was
  // when they were saved, so that the run goes on bit for bit. Everything the block's outputs and
  // updates depend on from then on, and nothing else: a ring buffer's live records, a hit
  // counter, a flag "no hit yet". The continuous state is the engine's (continuous_state()), not
  // part of it.
  virtual int discrete_state_size() const { return 0; }
  virtual void save_state(double* to) const { (void)to; }
  virtual void restore_state(const double* from) { (void)from; }
  // Continuous state (docs/diagram-format.md#31-continuous-time): a block that declared it says its size
  // once sizes are known, sets x_0 in `initialize`, and writes x' = f(t, x, u) into
  // state_derivative() in `derivatives` (phase 4, at the solver's times).
  virtual int continuous_state_size() const { return 0; }
  virtual void derivatives(const Step&) {}
  // After each step of the solver: puts the state back inside its limits; true if it moved.
  virtual bool project_state() { return false; }

  // Events (docs/diagram-format.md#events). A continuous-rate block under ode45/cvode with
  // zero_crossing (locating_events() true from infer_sizes on) may watch zero-crossing
  // functions g of its inputs and states: how many (once sizes are known), their values at the
  // present inputs and state (the engine calls it after the block's output at the same time),
  // the sign change each watches (asked again at every restart of the solver: it may depend on
  // the mode), what each is ("u - upper", for DIR/events.csv; asked once, before the run) and
  // what kind of event its crossing is.
  virtual int zero_crossing_count() const { return 0; }
  virtual void zero_crossings(const Step&, double* g) const { (void)g; }
  virtual Crossing zero_crossing_direction(int) const { return Crossing::Either; }
  virtual std::string zero_crossing_name(int i) const;  // "g1", "g2", ...
  virtual EventKind zero_crossing_kind(int) const { return EventKind::Crossing; }
  // After every major output pass (each grid time's phase 1, each event's recomputation), for a
  // block that watches functions: set the modes from the present inputs and state, which the
  // minor steps after it keep (Step::keep_modes). The place to clamp a state onto a limit.
  // True if a mode (or the state) changed: the solver then restarts.
  virtual bool refresh_modes(const Step&) { return false; }
  // Time events: a block that declared them (declare_time_events) says the earliest time > t at
  // which its output jumps (infinity: none), and what the jump is for DIR/events.csv. Under
  // zero crossing such a block's outputs hold between major times, as a piecewise-constant
  // one's do; the solver stops at that time exactly and the outputs are recomputed there.
  virtual double next_time_event(double t) const { (void)t; return std::numeric_limits<double>::infinity(); }
  virtual const char* time_event_name() const { return "jump"; }
  // A state output's value (add_state_output), from the state alone.
  virtual void state_output(int port, Signal out) { (void)port; (void)out; }
  // A link to a port this block does not have with its parameters as written, but would have
  // with another value (an Integrator's `x0` without `initial_source: "external"`): the hint
  // naming that parameter, or empty for a port it never has (then refused as a typo).
  virtual std::string absent_port_hint(bool input, const std::string& port) const {
    (void)input;
    (void)port;
    return {};
  }
  // Before the run: open logs, allocate what the run needs.
  virtual void start(RunSetup&) {}
  // After the run, whether it completed or failed midway.
  virtual void finish(const RunEnd&) {}

  int input_count() const { return static_cast<int>(inputs_.size()); }
  int output_count() const { return static_cast<int>(outputs_.size()); }
  const PortDecl& input_port(int i) const { return inputs_[i].decl; }
  const PortDecl& output_port(int i) const { return outputs_[i].decl; }
  bool has_state() const { return has_state_; }
  bool is_sink() const { return is_sink_; }
  bool has_continuous_state() const { return has_continuous_state_; }
  bool is_piecewise_constant() const { return piecewise_constant_; }
  bool has_continuous_form() const { return continuous_form_; }
  bool has_time_events() const { return time_events_; }
  bool output_repeatable() const { return output_repeatable_; }
  bool state_is_mode() const { return state_is_mode_; }
  // Under ode45/cvode with zero_crossing, for a continuous-rate block (set before infer_sizes).
  bool locating_events() const { return locating_; }
  // The parameter that sets the number of inputs (outputs), or null.
  const PortCount* input_count_source() const { return input_count_.parameter ? &input_count_ : nullptr; }
  const PortCount* output_count_source() const { return output_count_.parameter ? &output_count_ : nullptr; }
  const std::string& path() const { return params_.block(); }
  const std::string& type() const { return params_.type(); }
  // T: the block's sample period in seconds (dt unless it has a sample_time).
  double period() const { return period_; }
  // The parameters as resolved ($parameters, --set, defaults), kept for reports and tools.
  const Params& params() const { return params_; }

 protected:
  explicit Block(const Params& params) : params_(params) {}

  // Declarations, made in the constructor.
  int add_input(std::string name, bool feedthrough = true);
  int add_output(std::string name);
  // Room for `count` inputs, for a block that adds many (one allocation rather than several).
  void reserve_inputs(int count) { inputs_.reserve(static_cast<std::size_t>(count)); }
  // An output that shows only the block's state (Integrator's `state` port,
  // docs/diagram-format.md#events): it depends on no input at the same instant, so a loop
  // through it is no algebraic loop. The engine computes it in a block of its own placed before
  // this one (state_output writes it), so it shows the state before any reset at the same instant.
  int add_state_output(std::string name);
  // Says which parameter sets the number of inputs (outputs) in1..inN (out1..outN).
  void count_inputs_by(PortCount count) { input_count_ = count; }
  void count_outputs_by(PortCount count) { output_count_ = count; }
  void declare_state() { has_state_ = true; }
  void declare_sink() { is_sink_ = true; }
  void declare_continuous_state() { has_continuous_state_ = true; }
  // Outputs that change only at grid times (Step, a zero-order-hold FromWorkspace): inside an
  // integration they hold their value at t_k, so no discontinuity falls inside a solver's step.
  void declare_piecewise_constant() { piecewise_constant_ = true; }
  // A block with a discrete and a continuous form (PID, TransportDelay; docs/diagram-format.md#48-simulinks-common-blocks): without a
  // sample_time (its own or its subsystem's) under a solver other than `discrete` it is
  // continuous-rate, recomputed at the solver's times, though it declared state; otherwise it is
  // discrete. `continuous_rate()` says which, from `infer_sizes` on (continuous state, if the
  // continuous form has any, is then sized by continuous_state_size()).
  void declare_continuous_form() { continuous_form_ = true; }
  // Outputs that jump at times known from the parameters (Step, PulseGenerator): next_time_event.
  void declare_time_events() { time_events_ = true; }
  // `output` is a function of t, the inputs and the continuous state alone, with no effect of its
  // own at a solver's time (Step::integrating), and what it shows after a major time's call is
  // what such a call would show right after it. A solver's evaluation at the major time t_k and
  // the state phase 1 just saw (RK4's k1 = f(t_k, x_k), docs/diagram-format.md#31-continuous-time)
  // then takes phase 1's outputs instead of recomputing them, when every recomputed block says so.
  void declare_output_repeatable() { output_repeatable_ = true; }
  // A block whose only state is its mode (Relay's on/off): without a sample_time under zero
  // crossing it is continuous-rate, its state changed in refresh_modes, not in update.
  void declare_state_is_mode() { state_is_mode_ = true; }
  // Reports an event the block tested itself (a reset or a crossing seen at a grid time, when
  // nothing is located); a no-op outside a run.
  void report_event(const Step& step, EventKind kind, const char* what, Crossing direction = Crossing::Either) const {
    if (events_) events_->report(*this, step, kind, what, direction);
  }
  bool continuous_rate() const { return continuous_rate_; }

  // The signals, valid from `initialize` on.
  ConstSignal in(int i) const {
    const Buffer& b = inputs_[i].buffer;
    return ConstSignal(b.data, b.rows, b.cols);
  }
  Signal out(int i) {
    const Buffer& b = outputs_[i].buffer;
    return Signal(b.data, b.rows, b.cols);
  }
  Size input_size(int i) const { return {inputs_[i].buffer.rows, inputs_[i].buffer.cols}; }
  Size output_size(int i) const { return {outputs_[i].buffer.rows, outputs_[i].buffer.cols}; }
  // The size of an element-wise operation on all inputs with scalar expansion (Simulink's): the
  // inputs that are not 1x1 must all have one size, which is the result (1x1 when every input
  // is); a 1x1 beside them is expanded. Refuses an input of another size, naming it, the first
  // larger input and both sources, with `hint`.
  Size elementwise_size(const SizeContext& sizes, std::string_view hint) const;
  // The continuous state x and its derivative x', valid from `initialize` on.
  Eigen::Map<Eigen::VectorXd> continuous_state() { return {continuous_.x, continuous_.size}; }
  Eigen::Map<const Eigen::VectorXd> continuous_state() const { return {continuous_.x, continuous_.size}; }
  Eigen::Map<Eigen::VectorXd> state_derivative() { return {continuous_.dx, continuous_.size}; }
  // False when nothing reads output i: the block may skip computing it.
  bool output_used(int i) const { return outputs_[i].used; }

  // A failure during the run (exit 1): names the block, the step and the time.
  Error run_failure(const Step& step, const std::string& message) const;

 private:
  friend struct BlockAccess;  // the engine binds buffers and sets the period
  struct Buffer {
    double* data = nullptr;
    int rows = 0;
    int cols = 0;
  };
  struct InputPort {
    PortDecl decl;
    Buffer buffer;
  };
  struct OutputPort {
    PortDecl decl;
    Buffer buffer;
    bool used = false;
  };
  struct ContinuousState {
    double* x = nullptr;
    double* dx = nullptr;
    int size = 0;
  };
  // In the block itself for the usual few (no allocation, and near the block's other members
  // in the step loop); a block with more has them on the heap.
  SmallVector<InputPort, 2> inputs_;
  SmallVector<OutputPort, 1> outputs_;
  PortCount input_count_, output_count_;  // none: no parameter
  ContinuousState continuous_;
  bool has_state_ = false;
  bool is_sink_ = false;
  bool has_continuous_state_ = false;
  bool piecewise_constant_ = false;
  bool continuous_form_ = false;
  bool continuous_rate_ = false;
  bool time_events_ = false;
  bool output_repeatable_ = false;
  bool state_is_mode_ = false;
  bool locating_ = false;
  EventSink* events_ = nullptr;
  Params params_;  // its path and type too
  double period_ = 0;
};

// The engine's access to what a block keeps private.
struct BlockAccess {
  static void bind_input(Block& b, int i, double* data, Size s) { b.inputs_[i].buffer = {data, s.rows, s.cols}; }
  static void bind_output(Block& b, int i, double* data, Size s, bool used) {
    b.outputs_[i].buffer = {data, s.rows, s.cols};
    b.outputs_[i].used = used;
  }
  static void set_period(Block& b, double period) { b.period_ = period; }
  static void set_continuous_rate(Block& b, bool continuous) { b.continuous_rate_ = continuous; }
  static void set_locating_events(Block& b, bool locating) { b.locating_ = locating; }
  static void set_event_sink(Block& b, EventSink* events) { b.events_ = events; }
  static void bind_continuous_state(Block& b, double* x, double* dx, int size) { b.continuous_ = {x, dx, size}; }
  static const double* output_data(const Block& b, int i) { return b.outputs_[i].buffer.data; }
  static double* output_buffer(Block& b, int i) { return b.outputs_[i].buffer.data; }
  static double* input_buffer(Block& b, int i) { return b.inputs_[i].buffer.data; }
  static bool output_used(const Block& b, int i) { return b.outputs_[i].used; }
  static int output_elements(const Block& b, int i) { return b.outputs_[i].buffer.rows * b.outputs_[i].buffer.cols; }
  static Size input_size(const Block& b, int i) { return b.input_size(i); }
  static Size output_size(const Block& b, int i) { return b.output_size(i); }
};

}  // namespace blockrun
