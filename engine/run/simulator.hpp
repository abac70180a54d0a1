// Running a Program: the three phases of every step k = 0..N (docs/diagram-format.md#3-time-and-execution-order).
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/compile/enabled.hpp"
#include "engine/run/event_log.hpp"
#include "engine/run/log.hpp"
#include "engine/run/stop_request.hpp"
#include "engine/compile/program.hpp"

namespace blockrun {

// Where a run of the diagram (or a sweep) `name` writes when no out dir is given: out/<name>, with
// the name made one folder by file_name_of (engine/names.hpp), so that no name leads outside out/
// (docs/diagram-format.md#what-a-diagram-reads-and-writes).
std::filesystem::path default_out_dir(std::string_view name);

// The diagram's state between two steps (docs/diagram-format.md#operating-points): before phase 1
// of step `step`, at t = t_start + step*dt. states[b] is block b's (in Program::blocks' order): its
// continuous states, then its discrete ones (Block::save_state), then, for an enabled or
// triggered subsystem's gate (its first block), 1 if the subsystem ran at its last hit, else 0.
// In a start, an empty states[b] (or a states shorter than the blocks) keeps block b's initial state.
struct OperatingPoint {
  long step = 0;
  double t = 0;
  std::vector<std::vector<double>> states;
};

struct RunOptions {
  std::optional<std::filesystem::path> out_dir;  // sinks write DIR/<name>.csv
  // Keep logs in memory as well (default: yes without out_dir, no with it; a log on file is
  // read back when asked for as a matrix).
  std::optional<bool> keep_logs_in_memory;
  // Every sink's log format (blockrun --format csv|mat); unset: each sink's own `format`.
  std::optional<LogFormat> log_format;
  // false: the sinks that draw (Scope, ArmAnimation) only log, even with an out_dir (a sweep
  // keeps each case's logs, not its pictures).
  bool pictures = true;
  // Asked from outside (a signal handler, another thread) to end the run after the step in
  // progress; the run then finishes as a completed one does, up to that step.
  const StopRequest* stop = nullptr;
  // Called about 200 times along the run with (k, N).
  std::function<void(long, long)> progress;
  // Called once every sink has opened its log, before step 0 (blockrun says there how much a
  // long run will write).
  std::function<void(const LogBook&)> started;
  // Starts from an operating point instead of the initial states: the run covers its steps
  // step..N, with the times, sample hits and states of the uninterrupted run there.
  std::optional<OperatingPoint> start;
  // Hands the operating point at step `step` to `save` (between steps step - 1 and step) and
  // goes on; an Error it throws ends the run as a failure (a file that could not be written).
  struct SaveAt {
    long step = 0;
    std::function<void(const OperatingPoint&)> save;
  };
  std::optional<SaveAt> save_at;
};

struct RunResult {
  bool completed = false;
  // Ended by RunOptions::stop after step steps_run - 1 (its logs written as a completed run's,
  // up to that step); not completed.
  bool stopped = false;
  long steps_run = 0;   // steps that ran phases 1 and 2
  double seconds = 0;   // wall time of the step loop
  std::vector<std::filesystem::path> files;  // what the sinks wrote
  std::optional<Error> failure;              // why the run stopped midway
  long derivative_evaluations = 0;           // continuous time: how often the solver asked for x'
  // What the user should know of a run that did not fail: once per log that holds non-finite
  // values, "log_x: non-finite values from t = 309 on (first in column x)".
  std::vector<std::string> warnings;
  // Every located or tested event, in time order (docs/diagram-format.md#events); with an out
  // dir they are also DIR/events.csv.
  std::vector<Event> events;
  long first_step = 0;  // where the run began: 0, or RunOptions::start's step
};

class Simulator {
 public:
  explicit Simulator(Program program);
  ~Simulator();

  // Runs from t_start to t_final. A failure midway stops the run, still writes the logs up to
  // the failing step, and is returned in RunResult::failure (not thrown).
  RunResult run(const RunOptions& options = {});

  // The same run in pieces, for a caller that steps it (Python's advance_to): begin() prepares
  // it as run() does, advance_to(k) runs the steps up to and including k (at most N), and end()
  // finishes it as run() does at its end, writing the logs. advance_to returns false once the run
  // failed or was stopped (end() then says why); run() is begin, advance_to(N), end.
  void begin(const RunOptions& options = {});
  bool advance_to(long k);
  // advance_to(k) that `pause`, once asked, stops after the step in progress without ending the
  // run: it then returns true with next_step() <= k, and the next advance_to goes on from there,
  // as if never paused (Python's advance_to under Ctrl-C). False as advance_to(k) says. The run's
  // own RunOptions::stop is not looked at meanwhile.
  bool advance_to(long k, const StopRequest& pause);
  RunResult end();
  // The next step advance_to would run (0 after begin, N + 1 once the run is through).
  long next_step() const { return next_step_; }
  bool running() const { return running_; }

  const LogBook& logs() const { return logs_; }
  // Hands the logs over, memory and all, and takes another simulator's: a simulator of the same
  // diagram that adopts the logs of the one before fills their memory instead of faulting in
  // fresh pages (a sweep's thread runs case after case this way).
  LogBook release_logs() { return std::move(logs_); }
  void adopt_logs(LogBook&& logs) { logs_ = std::move(logs); }
  // Opens every sink's log in memory, as a run does before step 0, and runs no step: the logs'
  // names and column labels before anything runs (a sweep checks its metrics against them).
  const LogBook& open_logs();
  // A sink's log as rows of [t, values...] (its name: the block's path joined by dots).
  Eigen::MatrixXd log(const std::string& name) const { return logs_.get(name).matrix(); }
  const Program& program() const { return program_; }
  Program& program() { return program_; }

  // x' = f(x, u) and the outputs at step k's time, without side effects, for a linearization or a
  // trim (docs/diagram-format.md#linearization-and-trim): the continuous state set to x (size of
  // Program::continuous_state()), every block's output at step k in the modes of the last major
  // time (Step::keep_modes), then x' into xdot; `measure` is called while those outputs are in
  // place. The outputs, the state and its derivative are then put back as they were; no update
  // runs, so discrete states do not move. Between begin() (or advance_to) and end().
  void evaluate(long k, const double* x, double* xdot, const std::function<void()>& measure = {});
  // One period of a discrete diagram from step k, without side effects, for a discrete
  // linearization (docs/diagram-format.md#linearization-and-trim): the discrete states of the
  // blocks `stateful` (indices into Program::blocks, each its Block::discrete_state_size numbers,
  // in that order) set from x, every block's output at step k (each as at a hit), `measure`
  // called while they are in place, every update of step k, and the states of `stateful` after it
  // written into x_next (x_{k+1}). Every output and every block's discrete state is then put back
  // as it was. Between begin() (or advance_to) and end().
  void evaluate_discrete(long k, const std::vector<int>& stateful, const double* x, double* x_next,
                         const std::function<void()>& measure = {});

  // Operating points (docs/diagram-format.md#operating-points). How many numbers block b's state
  // is (OperatingPoint::states[b]), and the state now, before step next_step() (after begin, or
  // between advance_to calls).
  int state_size(int b) const;
  OperatingPoint operating_point() const;
  // Refuses a restart at step k that op.json could not make exact: a block with outputs that
  // does not hit at k holds an output from before, which no state keeps. The hint names the
  // nearest steps' times where every block hits.
  void check_restart_step(long k, const Where& where) const;

  // Re-sets the program's parameters, t_final and seed between runs (Program::set_parameters:
  // refused when they change a size; `diagram` and `registry` are those it was compiled from).
  // The next run is the run of compile(diagram, registry, options), bit for bit. Not while a run
  // is in progress (begin .. end).
  void set_parameters(const Diagram& diagram, const Registry& registry, const CompileOptions& options);

 private:
  struct Node {
    Block* block;
    long period;
    long countdown;
    bool hit;
    // The block's Block::output_function, or a function making the virtual call: what the
    // continuous part's evaluations call (set again in prepare, after start).
    Block::StepFunction output;
  };
  // A phase's blocks (indices into nodes_, in execution order) cut into runs where enabled
  // subsystems start and end: a run whose `group` is >= 0 starts that subsystem, and while it is
  // disabled the loop jumps to run `skip_to`, past every block inside it, with that one test. A
  // diagram without enabled subsystems has one run per phase.
  struct Run {
    int begin, end;  // into Phase::blocks
    int group;
    int skip_to;
  };
  struct Phase {
    std::vector<int> blocks;
    std::vector<Node*> nodes;  // &nodes_[blocks[j]], for the walk (nodes_ is not resized after)
    std::vector<Run> runs;
  };
  // An enabled or triggered subsystem while the run goes.
  struct Group {
    ProgramGroup span;
    const EnableGate* gate;     // an enabled subsystem's
    TriggerGate* trigger;       // a triggered subsystem's
    int last_nested;  // the groups g+1..last_nested are inside this one
    bool active;      // enabled at its last hit; triggered: runs at this major time
    bool gate_continuous;  // its gate is continuous-rate: under zero crossing, tested at events too
  };
  // A block's zero-crossing functions: g[first .. first + count) (docs/diagram-format.md#events).
  struct Watch {
    int node;
    int first;
    int count;
  };
  Phase phase(const std::vector<int>& blocks);
  bool open_gate(int g, const Step& step);
  bool gate_at_event(int g, const Step& step);
  // Events (docs/diagram-format.md#events).
  void prepare_events();
  void watched_values(const Step& step, double* g) const;
  bool log_crossings(const Step& step);
  bool refresh_modes(const Step& step);
  void grid_events(const Step& step);
  void event_pass(long k, double t);
  double next_time_event(double t);
  void prepare(const RunOptions& options);
  void restore(const OperatingPoint& start);
  bool held_at(long k, int* block) const;
  void finish(RunResult& result, long last_step, const RunOptions& options);
  void loop(long& k, long last, const StopRequest& stop);
  void general_step(long k, const Step& step);  // one step of loop() with rates or enabled subsystems
  class ContinuousPart;  // the continuous blocks as the solver's OdeSystem (phase 4)

  Program program_;
  LogBook logs_;
  std::vector<Node> nodes_;
  Phase producers_;  // blocks with output ports: phase 1 (a block without any has nothing to show)
  Phase sinks_;
  // Phase 2 of the plain loop, sinks_ in order: a sink's own row straight into its log's memory
  // where it has a Block::PlainRecord (log not null), its record() call otherwise. Set in prepare.
  struct SinkRecord {
    Node* node;
    Log* log;
    const double* values;
    Eigen::Index count;
  };
  std::vector<SinkRecord> records_;
  Phase stateful_;
  // Phases 1 and 3 of the plain loop, producers_ and stateful_ in order: each block's
  // Block::output_function / update_function, or a function that makes the virtual call. Set in
  // prepare, after start (the blocks' sizes and parameters are those of the run).
  struct StepCall {
    Block::StepFunction function;
    Block* block;
    const Node* node;
  };
  std::vector<StepCall> output_calls_;
  std::vector<StepCall> update_calls_;
  std::vector<Group> groups_;
  bool all_base_rate_ = true;
  const Node* current_ = nullptr;
  long logged_through_ = -1;  // the last step whose phases 1 and 2 ran
  std::unique_ptr<ContinuousPart> continuous_;
  // Events: the zero-crossing functions (under ode45/cvode with zero_crossing), their values at
  // the last major time and now, the directions the solver watches, what each is; the sources with
  // time events and their next ones; the blocks an event recomputes (continuous-rate ones, and
  // triggered subsystems' blocks, whose sinks record and whose discrete blocks update there).
  bool locating_ = false;
  std::vector<Watch> watches_;
  std::vector<double> g_now_;
  std::vector<CrossingWatch> g_watch_;  // each function since the last major time
  std::vector<signed char> g_change_;   // its change at this major time
  std::vector<int> root_directions_;
  std::vector<EventKind> function_kinds_;
  std::vector<std::string> function_names_;
  std::vector<int> function_watch_;  // per function: its Watch
  std::vector<int> timed_;           // nodes with time events
  std::vector<double> next_times_;   // per timed_: its next time event, from the last query
  Phase event_outputs_, event_sinks_, event_updates_;
  EventLog events_;
  long consecutive_events_ = 0;
  double last_event_t_ = 0;
  std::function<void(long, long)> progress_;
  // The run in progress (begin .. end).
  RunOptions options_;
  RunResult pending_;
  long next_step_ = 0;
  long first_step_ = 0;
  bool running_ = false;
  bool stopped_ = false;  // RunOptions::stop was asked
  std::chrono::steady_clock::duration looping_{};
};

}  // namespace blockrun
