// The block interface. A block type is one class: its constructor reads its parameters and
// declares its ports (which inputs are direct feedthrough), whether it has state and whether it
// records; `infer_sizes` says its output sizes from its input sizes; `output`, `record` and
// `update` are its equations, run in the spec's three phases (section 3).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/error.hpp"
#include "engine/params.hpp"
#include "engine/signal.hpp"

namespace blockrun {

class LogBook;

// The step being run: k counts from 0 at t_start, t = t_start + k*dt.
struct Step {
  long k = 0;
  double t = 0;
};

// Thrown by SizeContext::input when an input's size is not known yet; the engine calls
// infer_sizes again once it is.
struct SizeNotReady {};

// What a block sees while sizes are worked out (implemented by the engine).
class SizeContext {
 public:
  virtual ~SizeContext() = default;
  // The size of input i; throws SizeNotReady if it is not known yet.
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
  void expect_input(int i, Size expected, const std::string& why = {}) const;
  // Refuses input i unless it is a column vector; returns its length.
  int expect_vector(int i) const;
  // Refuses inputs i and j unless they have the same size; names both sources and sizes.
  void expect_same(int i, int j) const;
};

// Handed to a block before the run (`start`): where its logs go, how long the run is.
struct RunSetup {
  std::string log_name;                            // the block's path joined by dots
  std::optional<std::filesystem::path> out_dir;    // `--out DIR`, if any
  long steps = 0;                                  // N: the run has steps 0..N
  long hits = 0;                                   // how many times this block hits
  double dt = 0;
  double t_start = 0;
  LogBook* logs = nullptr;
  bool keep_logs_in_memory = true;
};

// Handed to a block after the run, also after a failure midway (the logs are still written).
struct RunEnd {
  bool completed = true;
  long last_step = 0;                              // the last step that ran phases 1 and 2
  std::optional<std::filesystem::path> out_dir;
  std::vector<std::filesystem::path>* files_written = nullptr;  // a block adds what it wrote
};

struct PortDecl {
  std::string name;
  bool feedthrough = true;
};

class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  // Output sizes from input sizes (and parameters). Called until it returns without asking for
  // an input whose size is unknown; refusals throw Error through the context's helpers.
  virtual void infer_sizes(SizeContext& sizes) = 0;
  // Before step 0 (and before every new run): set x_0, and the outputs a block with state shows
  // before its first hit. Outputs are zero when this is called.
  virtual void initialize() {}
  // Phase 1: outputs at step k from the state x_k and the inputs at k. Not called on a block
  // without output ports (a sink's work is `record`, a stateful block's `update`).
  virtual void output(const Step&) {}
  // Phase 2 (sinks): record the inputs at k.
  virtual void record(const Step&) {}
  // Phase 3 (blocks with state): x_{k+1} from x_k and the inputs at k.
  virtual void update(const Step&) {}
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
  const std::string& path() const { return path_; }
  const std::string& type() const { return type_; }
  // T: the block's sample period in seconds (dt unless it has a sample_time).
  double period() const { return period_; }
  // The parameters as resolved ($parameters, --set, defaults), kept for reports and tools.
  const Params& params() const { return params_; }

 protected:
  explicit Block(const Params& params) : path_(params.block()), type_(params.type()), params_(params) {}

  // Declarations, made in the constructor.
  int add_input(std::string name, bool feedthrough = true);
  int add_output(std::string name);
  void set_feedthrough(int input, bool feedthrough) { inputs_[input].decl.feedthrough = feedthrough; }
  void declare_state() { has_state_ = true; }
  void declare_sink() { is_sink_ = true; }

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
  Size elementwise_size(const SizeContext& sizes, const std::string& hint) const;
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
  std::vector<InputPort> inputs_;
  std::vector<OutputPort> outputs_;
  bool has_state_ = false;
  bool is_sink_ = false;
  std::string path_;
  std::string type_;
  Params params_;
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
  static Size input_size(const Block& b, int i) { return b.input_size(i); }
  static Size output_size(const Block& b, int i) { return b.output_size(i); }
};

}  // namespace blockrun
