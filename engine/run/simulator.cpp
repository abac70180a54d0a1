#include "engine/run/simulator.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <thread>
#include <utility>

#include "engine/names.hpp"
#include "engine/run/algebraic_loop.hpp"

namespace blockrun {

std::filesystem::path default_out_dir(std::string_view name) { return std::filesystem::path("out") / file_name_of(name); }

namespace {

// Runs f(node) for each block of a phase (Simulator::Phase) that is not inside a disabled enabled
// subsystem; gate(g) says whether subsystem g runs (phase 1 evaluates its enable there), and
// skipped(g) is told of each subsystem passed over. The walk is over the phase's own list of
// nodes, decided when it was built: a load, the call, and nothing else per block.
template <class Phase, class Gate, class Skipped, class F>
inline void for_each_running(const Phase& phase, Gate&& gate, Skipped&& skipped, F&& f) {
  auto* const* const nodes = phase.nodes.data();
  const std::size_t runs = phase.runs.size();
  for (std::size_t r = 0; r < runs;) {
    const auto& run = phase.runs[r];
    if (run.group >= 0 && !gate(run.group)) {
      skipped(run.group);
      r = static_cast<std::size_t>(run.skip_to);
      continue;
    }
    for (int j = run.begin, end = run.end; j < end; ++j) f(nodes[j]);
    ++r;
  }
}

// What a block without a step function of its own is called through (Block::output_function).
void virtual_output(Block& block, const Step& step) { block.output(step); }
void virtual_update(Block& block, const Step& step) { block.update(step); }

}  // namespace

// Phase 4 (docs/diagram-format.md#31-continuous-time): the continuous blocks as the solver sees them. x' at (tau, xi): the
// continuous-rate blocks that the derivatives depend on recompute their outputs at tau in the
// sorted order, then every block with continuous state writes its x'. Every other output holds
// its phase-1 value (a zero-order hold), so a solver that carries history restarts wherever one
// of those held values changed.
class Simulator::ContinuousPart final : public OdeSystem {
 public:
  explicit ContinuousPart(Simulator& sim)
      : sim_(sim), dummy_(sim.program_.continuous_state().empty()), ungated_(sim.groups_.empty()) {
    const auto& blocks = sim.program_.blocks();
    const int n = static_cast<int>(blocks.size());
    std::vector<char> needed(n, 0);
    std::vector<int> pending, recomputed, integrated;
    for (int b = 0; b < n; ++b) {
      if (blocks[b].state_size == 0) continue;
      integrated.push_back(b);
      for (const auto& [src, port] : blocks[b].sources) pending.push_back(src);
    }
    // The zero-crossing functions read their blocks' inputs at the solver's times as well.
    std::vector<char> watching(n, 0);
    for (const Watch& w : sim.watches_) {
      watching[w.node] = 1;
      for (const auto& [src, port] : blocks[w.node].sources) pending.push_back(src);
    }
    // Outputs that change only at major times: piecewise-constant sources, and under zero crossing
    // the sources with time events (the solver stops at those).
    const bool locating = sim.locating_;
    const auto held_source = [locating](const ProgramBlock& pb) {
      return pb.block->is_piecewise_constant() || (locating && pb.block->has_time_events());
    };
    // Back from the derivatives' inputs along feedthrough paths, through continuous-rate blocks.
    while (!pending.empty()) {
      const int b = pending.back();
      pending.pop_back();
      const ProgramBlock& pb = blocks[b];
      if (needed[b] || !pb.continuous_rate || held_source(pb)) continue;
      needed[b] = 1;
      for (int i = 0; i < pb.block->input_count(); ++i)
        if (pb.block->input_port(i).feedthrough) pending.push_back(pb.sources[i].first);
    }
    for (int b = 0; b < n; ++b)
      if (needed[b] && blocks[b].block->output_count() > 0) recomputed.push_back(b);
    // The held outputs that the recomputed and integrated blocks read.
    std::vector<char> seen(n, 0);
    // (A recomputed block reads only its feedthrough inputs at tau: a TransportDelay's records
    // change at every grid time, but not its output's continuity, so they are not held values.)
    auto hold = [&](int b, bool feedthrough_only) {
      for (int i = 0; i < blocks[b].block->input_count(); ++i) {
        const auto [src, port] = blocks[b].sources[i];
        if (feedthrough_only && !blocks[b].block->input_port(i).feedthrough) continue;
        if (needed[src] || seen[src]) continue;
        seen[src] = 1;
        for (int o = 0; o < blocks[src].block->output_count(); ++o) {
          held_.emplace_back(BlockAccess::output_data(*blocks[src].block, o),
                             BlockAccess::output_elements(*blocks[src].block, o));
        }
      }
    };
    for (int b : recomputed) hold(b, true);
    for (int b : integrated) hold(b, false);
    for (int b = 0; b < n; ++b)
      if (watching[b]) hold(b, false);
    std::erase_if(recomputed, [&](int b) { return blocks[b].solved_in_loop; });  // their LoopCut runs them
    recomputed_ = sim.phase(recomputed);
    integrated_ = sim.phase(integrated);
    // Phase 1's outputs stand for an evaluation at (t_k, x_k) when every recomputed block's output
    // is repeatable and computed at every grid time; under zero crossing the modes differ.
    reuse_major_outputs_ = !sim.locating_;
    for (int b : recomputed)
      if (!blocks[b].block->output_repeatable() || blocks[b].period_steps != 1 || blocks[b].offset_steps != 0)
        reuse_major_outputs_ = false;
    if (reuse_major_outputs_) major_state_.assign(sim.program_.continuous_state().size(), 0.0);
    std::size_t total = 0;
    for (const auto& h : held_) total += static_cast<std::size_t>(h.second);
    held_values_.assign(total, 0.0);
    state_at_end_.assign(sim.program_.continuous_state().size(), 0.0);
    solver_ = make_solver(sim.program_.solver());
  }

  int root_count() const override { return static_cast<int>(sim_.g_now_.size()); }
  const int* root_directions() const override { return sim_.root_directions_.data(); }

  // g at (tau, xi): the recomputed blocks' outputs at tau in their modes, then each function.
  void roots(double t, const double* x, double* g) override {
    recompute(t, x);
    sim_.watched_values(Step{k_, t, true, false, true}, g);
  }

  // A diagram without continuous state that locates events integrates one state x' = 0 of its
  // own, so that the solver's root finding runs between grid times all the same.
  int size() const override { return dummy_ ? 1 : static_cast<int>(sim_.program_.continuous_state().size()); }
  double* state() override { return dummy_ ? &dummy_state_ : sim_.program_.continuous_state().data(); }

  void reset(double t0) {
    solver_->reset(*this, t0);
    restart_ = true;
    fresh_ = false;
  }

  // After phase 1 at the grid time t: the recomputed blocks' outputs are those at (t, x) for the
  // state x now, until an evaluation elsewhere overwrites them.
  void major_outputs(double t) {
    if (!reuse_major_outputs_) return;
    const std::vector<double>& x = sim_.program_.continuous_state();
    copy_values(x.data(), static_cast<Eigen::Index>(x.size()), major_state_.data());
    major_t_ = t;
    fresh_ = true;
  }

  // The continuous-rate blocks the derivatives and the zero-crossing functions read, at (tau, xi).
  void recompute(double t, const double* x) {
    double* const state = this->state();
    if (x != state) copy_values(x, size(), state);  // none when the solver evaluates in place
    if (fresh_) {
      if (t == major_t_ && same_bits(x, major_state_.data(), major_state_.size())) return;
      fresh_ = false;
    }
    const Step step{k_, t, sim_.locating_, false, true};
    if (ungated_) {  // no enabled subsystem: the nodes in their order, no run to test
      for (Node* node : recomputed_.nodes) {
        sim_.current_ = node;
        node->output(*node->block, step);
      }
      return;
    }
    const Group* const groups = sim_.groups_.data();
    const auto running = [groups](int g) { return groups[g].active; };
    for_each_running(recomputed_, running, [](int) {}, [&](Node* node) {
      sim_.current_ = node;
      node->output(*node->block, step);
    });
  }

  void derivatives(double t, const double* x, double* xdot) override {
    recompute(t, x);
    const int n = size();
    const Step step{k_, t, sim_.locating_, false, true};
    const Group* const groups = sim_.groups_.data();
    const auto running = [groups](int g) { return groups[g].active; };
    double* const dx = dummy_ ? &dummy_dx_ : sim_.program_.state_derivatives().data();
    // A disabled subsystem's continuous states are frozen: x' = 0.
    const auto frozen = [groups, dx](int g) {
      std::fill(dx + groups[g].span.state_begin, dx + groups[g].span.state_end, 0.0);
    };
    if (ungated_) {
      for (Node* node : integrated_.nodes) {
        sim_.current_ = node;
        node->block->derivatives(step);
      }
    } else {
      for_each_running(integrated_, running, frozen, [&](Node* node) {
        sim_.current_ = node;
        node->block->derivatives(step);
      });
    }
    // x' finite: one test of the whole vector after the walk, the block named only when it is
    // not (each block's derivatives write its own states' x' and nothing else, and none throws).
    if (any_non_finite(dx, static_cast<std::size_t>(n))) [[unlikely]]
      name_not_finite(step, dx);
    sim_.current_ = nullptr;  // a solver's own failure names no block
    if (xdot != dx) copy_values(dx, n, xdot);
  }

  // Phase 4 of step k: the continuous states from t_k to t_{k+1}, stopping at each time event
  // and located crossing on the way (docs/diagram-format.md#events).
  void advance(long k, double t, double t_next) {
    k_ = k;
    bool changed = restart_;
    // A state set outside the solver since the last interval (a reset at a grid time, a clamp).
    const double* const x = state();
    if (!same_bits(x, state_at_end_.data(), state_at_end_.size())) changed = true;
    double* snapshot = held_values_.data();
    for (const auto& [data, count] : held_) {
      if (std::memcmp(snapshot, data, sizeof(double) * static_cast<std::size_t>(count)) != 0) {
        std::memcpy(snapshot, data, sizeof(double) * static_cast<std::size_t>(count));
        changed = true;
      }
      snapshot += count;
    }
    bool moved = false;
    Node* const nodes = sim_.nodes_.data();
    for (;;) {
      const double t_stop = sim_.timed_.empty() ? t_next : std::min(t_next, sim_.next_time_event(t));
      sim_.current_ = nullptr;
      double reached = t_stop;
      // A time event closer than rounding to t: it is at t (no step that short can be taken).
      if (t_stop - t > 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t))) {
        try {
          reached = solver_->advance(t, t_stop, changed);
        } catch (const ToleranceFailure& failure) {
          throw name_dominant_states(failure);
        }
      }
      for (int i : integrated_.blocks) moved = nodes[i].block->project_state() || moved;
      if (reached >= t_next) break;
      fresh_ = false;
      sim_.event_pass(k, reached);  // a time event or a located crossing, before t_{k+1}
      changed = true;
      t = reached;
    }
    restart_ = moved;
    copy_values(x, static_cast<Eigen::Index>(state_at_end_.size()), state_at_end_.data());
  }

  // An enabled subsystem opened or closed (or reset its states): x' jumps, so the solver restarts.
  void restart() { restart_ = true; }

  long evaluations() const { return solver_->evaluations(); }

 private:
  // a[0 .. n) and b[0 .. n) are the same bit for bit (memcmp's answer, without its call).
  static bool same_bits(const double* a, const double* b, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t x, y;
      std::memcpy(&x, a + i, sizeof x);
      std::memcpy(&y, b + i, sizeof y);
      if (x != y) return false;
    }
    return true;
  }

  // The first integrated block, in their order, with a derivative that is not finite, and its
  // first such state.
  [[noreturn, gnu::noinline, gnu::cold]] void name_not_finite(const Step& step, const double* dx) const {
    Node* const nodes = sim_.nodes_.data();
    const auto& blocks = sim_.program_.blocks();
    for (Node* node : integrated_.nodes) {
      const ProgramBlock& b = blocks[static_cast<std::size_t>(node - nodes)];
      for (int j = b.state_offset; j < b.state_offset + b.state_size; ++j) {
        if (std::isfinite(dx[j])) continue;
        sim_.current_ = node;
        not_finite(step, b, j - b.state_offset, dx[j]);
      }
    }
    throw run_error("a derivative is not finite at step " + std::to_string(step.k), Where{});  // not reached
  }

  // Out of line, and called only from name_not_finite: its text would give every evaluation a
  // large stack frame.
  [[noreturn, gnu::noinline, gnu::cold]] void not_finite(const Step& step, const ProgramBlock& b, int element, double value) const {
    const std::string text = "the derivative of state " + std::to_string(element + 1) + " is " +
                             (std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf") + " at step " + std::to_string(step.k) +
                             " (t = " + number_text(step.t) + ")";
    throw run_error(text + ": not finite", b.where());
  }

  // The solver's failure with the blocks of the states whose error dominates: where the first is
  // written, and "state 2 of 'x' (Integrator)" for each (docs/diagram-format.md#the-four-phases-of-a-step).
  Error name_dominant_states(const ToleranceFailure& failure) const {
    const auto& blocks = sim_.program_.blocks();
    std::string named;
    Where where;
    for (int j : failure.components) {
      for (const ProgramBlock& b : blocks) {
        if (j < b.state_offset || j >= b.state_offset + b.state_size) continue;
        named += (named.empty() ? "" : ", ") + std::string("state ") + std::to_string(j - b.state_offset + 1) + " of '" +
                 b.path + "' (" + b.type + ")";
        if (where.block.empty()) where = b.where();
        break;
      }
    }
    if (named.empty()) return failure;
    return Error(failure.message() + ": the error is largest in " + named, where, failure.hint(), Error::Kind::RunFailed);
  }

  Simulator& sim_;
  Phase recomputed_;   // in the sorted order
  Phase integrated_;   // the blocks with continuous state
  std::vector<std::pair<const double*, int>> held_;  // held outputs the continuous part reads
  std::vector<double> held_values_;                  // their values at the last interval
  std::vector<double> state_at_end_;                 // the state where the last interval ended
  const bool dummy_;                                 // no continuous state: one x' = 0 of its own
  const bool ungated_;                               // no enabled or triggered subsystem
  double dummy_state_ = 0, dummy_dx_ = 0;
  std::unique_ptr<Solver> solver_;
  long k_ = 0;
  bool restart_ = true;
  bool reuse_major_outputs_ = false;  // phase 1's outputs stand for an evaluation at (t_k, x_k)
  bool fresh_ = false;                // they are in place: no evaluation since phase 1
  double major_t_ = 0;
  std::vector<double> major_state_;   // the state phase 1 saw
};

Simulator::~Simulator() = default;

Simulator::Simulator(Program program) : program_(std::move(program)) {
  attach_loop_solvers(program_);  // docs/diagram-format.md#algebraic-loops
  const auto& spans = program_.groups();
  for (std::size_t g = 0; g < spans.size(); ++g) {
    std::size_t last = g;
    while (last + 1 < spans.size() && spans[last + 1].begin < spans[g].end) ++last;
    Block* first = program_.blocks()[spans[g].begin].block.get();
    groups_.push_back({spans[g], dynamic_cast<const EnableGate*>(first), dynamic_cast<TriggerGate*>(first),
                       static_cast<int>(last), false, program_.blocks()[spans[g].begin].continuous_rate});
  }
  std::vector<int> producers, sinks, stateful;
  for (auto& b : program_.blocks()) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back({b.block.get(), b.period_steps, b.offset_steps, false, &virtual_output});
    if (b.block->output_count() > 0 && !b.solved_in_loop) producers.push_back(index);
    if (b.block->is_sink()) sinks.push_back(index);
    if (b.block->has_state()) stateful.push_back(index);
    if (b.period_steps != 1) all_base_rate_ = false;
  }
  producers_ = phase(producers);
  sinks_ = phase(sinks);
  stateful_ = phase(stateful);
  prepare_events();
  if (!program_.continuous_state().empty() || (locating_ && (!watches_.empty() || !timed_.empty())))
    continuous_ = std::make_unique<ContinuousPart>(*this);
}

void Simulator::set_parameters(const Diagram& diagram, const Registry& registry, const CompileOptions& options) {
  if (running_) throw Error("the parameters of a compiled diagram cannot change while it runs", {}, "end the run first");
  // The blocks replaced are the same kinds, with the same ports and functions: only what points
  // at them changes.
  for (int i : program_.set_parameters(diagram, registry, options)) {
    nodes_[i].block = program_.blocks()[i].block.get();
    nodes_[i].output = &virtual_output;  // until prepare asks the new block
    BlockAccess::set_event_sink(*nodes_[i].block, &events_);
  }
  for (std::size_t f = 0; f < function_watch_.size(); ++f) {
    const Watch& w = watches_[function_watch_[f]];
    const int index = static_cast<int>(f) - w.first;
    function_kinds_[f] = nodes_[w.node].block->zero_crossing_kind(index);
    function_names_[f] = nodes_[w.node].block->zero_crossing_name(index);
  }
}

// What events need, decided once (docs/diagram-format.md#events): every block's event sink, the
// zero-crossing functions of the blocks that locate them, the sources with time events, and the
// blocks an event between grid times recomputes.
void Simulator::prepare_events() {
  locating_ = program_.locates_events();
  std::vector<char> in_triggered(nodes_.size(), 0);
  for (const Group& g : groups_)
    if (g.trigger)
      for (int b = g.span.begin + 1; b < g.span.end; ++b) in_triggered[b] = 1;
  std::vector<int> outputs, sinks, updates;
  int functions = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    ProgramBlock& b = program_.blocks()[i];
    BlockAccess::set_event_sink(*b.block, &events_);
    if (locating_ && b.block->has_time_events() && b.continuous_rate) timed_.push_back(static_cast<int>(i));
    if (b.block->locating_events()) {
      const int count = b.block->zero_crossing_count();
      if (count > 0) {
        watches_.push_back({static_cast<int>(i), functions, count});
        for (int f = 0; f < count; ++f) {
          function_kinds_.push_back(b.block->zero_crossing_kind(f));
          function_names_.push_back(b.block->zero_crossing_name(f));
          function_watch_.push_back(static_cast<int>(watches_.size()) - 1);
        }
        functions += count;
      }
    }
    if (b.block->output_count() > 0 && !b.solved_in_loop && (b.continuous_rate || in_triggered[i]))
      outputs.push_back(static_cast<int>(i));
    if (in_triggered[i] && b.block->is_sink()) sinks.push_back(static_cast<int>(i));
    if (in_triggered[i] && b.block->has_state()) updates.push_back(static_cast<int>(i));
  }
  g_now_.assign(functions, 0.0);
  g_watch_.assign(functions, CrossingWatch());
  g_change_.assign(functions, 0);
  root_directions_.assign(functions, 0);
  next_times_.assign(timed_.size(), 0.0);
  event_outputs_ = phase(outputs);
  event_sinks_ = phase(sinks);
  event_updates_ = phase(updates);
}

// The zero-crossing functions at the present inputs and states.
void Simulator::watched_values(const Step& step, double* g) const {
  for (const Watch& w : watches_) nodes_[w.node].block->zero_crossings(step, g + w.first);
}

// After a major output pass: the watched crossings since the last major time, each logged (a
// trigger is logged by its subsystem's gate when the subsystem runs). True if any.
bool Simulator::log_crossings(const Step& step) {
  watched_values(step, g_now_.data());
  bool any = false;
  for (std::size_t f = 0; f < g_now_.size(); ++f) {
    const int change = g_watch_[f].change(g_now_[f], step.at_event);
    g_change_[f] = static_cast<signed char>(change);
    if (!watched(static_cast<Crossing>(root_directions_[f]), change)) continue;
    any = true;
    if (function_kinds_[f] == EventKind::Trigger) continue;
    events_.report(*nodes_[watches_[function_watch_[f]].node].block, step, function_kinds_[f],
                   function_names_[f].c_str(), direction_of(change));
  }
  return any;
}

// Every watching block sets its modes from the present inputs (Block::refresh_modes); then the
// functions' values and directions as the next interval starts. True if a mode or state changed.
bool Simulator::refresh_modes(const Step& step) {
  bool changed = false;
  for (const Watch& w : watches_) {
    current_ = &nodes_[w.node];
    changed = nodes_[w.node].block->refresh_modes(step) || changed;
  }
  current_ = nullptr;
  watched_values(step, g_now_.data());
  for (std::size_t f = 0; f < g_now_.size(); ++f) g_watch_[f].remember(g_now_[f], g_change_[f], step.at_event);
  for (const Watch& w : watches_)
    for (int f = 0; f < w.count; ++f)
      root_directions_[w.first + f] = static_cast<int>(nodes_[w.node].block->zero_crossing_direction(f));
  return changed;
}

// After phase 1 at a grid time, under zero crossing: crossings since the last major time that
// the solver did not stop at (a discrete signal's jump, a root at the grid time itself) are
// events there; the solver restarts where a crossing or a mode change makes x' jump.
void Simulator::grid_events(const Step& step) {
  const bool crossings = log_crossings(step);
  const bool modes = refresh_modes(step);
  if ((crossings || modes) && continuous_) continuous_->restart();
}

// The earliest time event after t, and for each source its own (next_times_).
double Simulator::next_time_event(double t) {
  double earliest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < timed_.size(); ++i) {
    next_times_[i] = nodes_[timed_[i]].block->next_time_event(t);
    earliest = std::min(earliest, next_times_[i]);
  }
  return earliest;
}

// An event between t_k and t_{k+1} (at a time event, or a located crossing): the continuous-rate
// blocks' outputs at t, with the triggered subsystems that fire there (outputs, records, updates),
// the crossings logged, the modes refreshed; the solver then restarts at t. Stops a run whose
// events come closer than 1e-9*max(1, |t|) more than max_consecutive_events times in a row.
void Simulator::event_pass(long k, double t) {
  const Step step{k, t, false, true};
  const std::size_t logged = events_.records().size();
  for (std::size_t i = 0; i < timed_.size(); ++i)
    if (next_times_[i] <= t) events_.report(*nodes_[timed_[i]].block, step, EventKind::Time,
                                            nodes_[timed_[i]].block->time_event_name(), Crossing::Either);
  const auto gate = [this, &step](int g) { return gate_at_event(g, step); };
  const Group* const groups = groups_.data();
  const auto fired = [groups](int g) { return groups[g].active && groups[g].trigger; };
  const auto nothing = [](int) {};
  for_each_running(event_outputs_, gate, nothing, [&](Node* node) {
    current_ = node;
    node->block->output(step);
  });
  for_each_running(event_sinks_, fired, nothing, [&](Node* node) {
    current_ = node;
    node->block->record(step);
  });
  for_each_running(event_updates_, fired, nothing, [&](Node* node) {
    current_ = node;
    node->block->update(step);
  });
  current_ = nullptr;
  log_crossings(step);
  refresh_modes(step);
  if (t - last_event_t_ < 1e-9 * std::max(1.0, std::abs(t))) {
    if (++consecutive_events_ > program_.max_consecutive_events()) {
      const Block* block = events_.records().size() > logged ? events_.records().back().block : nullptr;
      std::string what = "more than " + std::to_string(program_.max_consecutive_events()) +
                         " events in a row, each less than " + number_text(1e-9 * std::max(1.0, std::abs(t))) +
                         " s after the one before (chattering), at step " + std::to_string(k) + " (t = " + number_text(t) + ")";
      Where where;
      if (block) {
        const auto& last = events_.records().back();
        what += ": the last one " + std::string(event_kind_name(last.kind)) + " '" + EventLog::detail(last) + "' of '" +
                block->path() + "' (" + block->type() + ")";
        where = block->params().where();
      }
      throw Error(what, where,
                  "raise simulation.max_consecutive_events (now " + std::to_string(program_.max_consecutive_events()) +
                      ") to let it go on, or change the model so that its events do not accumulate (a bouncing ball "
                      "comes to rest: stop it with a velocity threshold)",
                  Error::Kind::RunFailed);
    }
  } else {
    consecutive_events_ = 0;
  }
  last_event_t_ = t;
}

// Cuts a phase's blocks where each enabled subsystem starts and ends (groups_ are listed by start,
// so where one ends the enclosing one goes on).
Simulator::Phase Simulator::phase(const std::vector<int>& blocks) {
  Phase p;
  p.blocks = blocks;
  for (int i : blocks) p.nodes.push_back(&nodes_[static_cast<std::size_t>(i)]);
  struct Edge {
    int position, group;
    bool start;
  };
  std::vector<Edge> edges;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    edges.push_back({groups_[g].span.begin, static_cast<int>(g), true});
    edges.push_back({groups_[g].span.end, static_cast<int>(g), false});
  }
  // By position; where several meet, ends before starts and inner ends (later groups) first.
  std::stable_sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    if (a.position != b.position) return a.position < b.position;
    if (a.start != b.start) return !a.start;
    return a.start ? a.group < b.group : a.group > b.group;
  });
  std::vector<int> first_run(groups_.size(), -1);
  int begin = 0, next = 0, open = -1;
  const int n = static_cast<int>(blocks.size());
  auto close = [&](int position) {
    while (next < n && blocks[next] < position) ++next;
    p.runs.push_back({begin, next, open, -1});
    begin = next;
  };
  for (const Edge& e : edges) {
    close(e.position);
    if (e.start) {
      open = e.group;
      first_run[e.group] = static_cast<int>(p.runs.size());
    } else {
      open = -1;
      p.runs[first_run[e.group]].skip_to = static_cast<int>(p.runs.size());
    }
  }
  close(static_cast<int>(nodes_.size()) + 1);
  return p;
}

// At phase 1, where enabled subsystem g starts in the order: at its hits, its enable decides
// whether it runs; a subsystem enabled again with on_enable "reset" initialises its states again
// (nested subsystems' too), and one disabled leaves the subsystems inside it disabled, so that they
// too are enabled again (and reset) when it is.
bool Simulator::open_gate(int g, const Step& step) {
  Group& group = groups_[g];
  if (group.trigger) {  // runs at this hit only if its trigger fired since the last test
    group.active = (all_base_rate_ || nodes_[group.span.begin].hit) && group.trigger->fired(step);
    if (!group.active)
      for (int h = g + 1; h <= group.last_nested; ++h) groups_[h].active = false;
    return group.active;
  }
  if (!all_base_rate_ && !nodes_[group.span.begin].hit) return group.active;
  const bool open = group.gate->open();
  if (open == group.active) return open;
  group.active = open;
  if (open && group.span.reset) {
    for (int i = group.span.begin; i < group.span.end; ++i) {
      const ProgramBlock& b = program_.blocks()[i];
      if (b.block->has_state() || b.state_size > 0) {
        current_ = &nodes_[i];
        b.block->initialize();
      }
    }
  }
  if (!open)
    for (int h = g + 1; h <= group.last_nested; ++h) groups_[h].active = false;
  if (continuous_) continuous_->restart();
  return open;
}

// At an event between grid times: a subsystem whose gate is continuous-rate is tested there as
// at a hit; any other keeps what its last hit decided (a triggered one does not run).
bool Simulator::gate_at_event(int g, const Step& step) {
  Group& group = groups_[g];
  if (group.gate_continuous) {
    const bool hit = nodes_[group.span.begin].hit;
    nodes_[group.span.begin].hit = true;
    const bool open = open_gate(g, step);
    nodes_[group.span.begin].hit = hit;
    return open;
  }
  if (group.trigger) group.active = false;
  return group.active;
}

void Simulator::prepare(const RunOptions& options) {
  logs_.clear();
  std::fill(program_.arena().begin(), program_.arena().end(), 0.0);
  std::fill(program_.continuous_state().begin(), program_.continuous_state().end(), 0.0);
  if (options.out_dir) {
    std::error_code ec;
    std::filesystem::create_directories(*options.out_dir, ec);
    if (ec) throw write_failure(options.out_dir->string(), "the out folder", ec.value());
  }
  const long n = program_.steps();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    ProgramBlock& b = program_.blocks()[i];
    nodes_[i].countdown = b.offset_steps;
    nodes_[i].hit = false;
    b.block->initialize();
    RunSetup setup;
    setup.log_name = b.path;
    std::replace(setup.log_name.begin(), setup.log_name.end(), '/', '.');
    setup.out_dir = options.out_dir;
    setup.steps = n;
    setup.hits = n >= b.offset_steps ? (n - b.offset_steps) / b.period_steps + 1 : 0;
    setup.dt = program_.dt();
    setup.t_start = program_.t_start();
    setup.seed = program_.seed();
    setup.logs = &logs_;
    setup.keep_logs_in_memory = options.keep_logs_in_memory.value_or(!options.out_dir);
    setup.log_format = options.log_format;
    setup.pictures = options.pictures;
    try {
      b.block->start(setup);
    } catch (const Error& e) {
      throw e.with_where(b.where());
    } catch (const std::exception& e) {  // out of memory for its buffers, say
      throw Error(exception_text(e) + " while preparing its run").with_where(b.where());
    }
  }
  records_.clear();
  for (Node* node : sinks_.nodes) {
    const Block::PlainRecord plain = node->block->plain_record();
    records_.push_back({node, plain.log, plain.values, plain.count});
  }
  for (Node& node : nodes_) {
    const Block::StepFunction f = node.block->output_function();
    node.output = f ? f : &virtual_output;
  }
  output_calls_.clear();
  for (const Node* node : producers_.nodes) output_calls_.push_back({node->output, node->block, node});
  update_calls_.clear();
  for (const Node* node : stateful_.nodes) {
    const Block::StepFunction f = node->block->update_function();
    update_calls_.push_back({f ? f : &virtual_update, node->block, node});
  }
  for (Group& g : groups_) g.active = false;  // zeros out until the first enabled step
  events_.clear();
  for (CrossingWatch& w : g_watch_) w.forget();
  std::fill(g_change_.begin(), g_change_.end(), 0);
  consecutive_events_ = 0;
  last_event_t_ = -std::numeric_limits<double>::infinity();
  if (continuous_) continuous_->reset(program_.t_start());
}

namespace {
// A sink's row into its log: copy_values, with the count known to the compiler for four values (a
// SCARA's joints, a quaternion), so that it writes them out.
inline void copy_row_values(const double* __restrict from, Eigen::Index n, double* __restrict to) {
  if (n == 4)
    copy_values(from, 4, to);
  else
    copy_values(from, n, to);
}
}  // namespace

void Simulator::loop(long& k, long last, const StopRequest& stop) {
  const long n = program_.steps();
  const double t_start = program_.t_start();
  const double dt = program_.dt();
  const long progress_every = std::max(1L, n / 200);
  const bool report_progress = static_cast<bool>(progress_);
  long next_progress = report_progress ? (k + progress_every - 1) / progress_every * progress_every : n + 1;
  // Every block at the base rate and no enabled subsystem (each phase one run of its blocks): the
  // three phases walk plain arrays read here once, where the general walks read the phases again
  // at every step (a block's call could change them, as far as the compiler knows).
  const bool plain = all_base_rate_ && groups_.empty();
  const StepCall* const outputs = output_calls_.data();
  const StepCall* const outputs_end = outputs + output_calls_.size();
  const SinkRecord* const records = records_.data();
  const SinkRecord* const records_end = records + records_.size();
  const StepCall* const updates = update_calls_.data();
  const StepCall* const updates_end = updates + update_calls_.size();
  ContinuousPart* const continuous = continuous_.get();
  const bool locating = locating_;

  for (; k <= last; ++k) {
    const Step step{k, t_start + static_cast<double>(k) * dt};
    if (plain) [[likely]] {
      for (const StepCall* c = outputs; c != outputs_end; ++c) {  // 1. outputs, in execution order
        current_ = c->node;
        c->function(*c->block, step);
      }
      if (continuous) continuous->major_outputs(step.t);
      if (locating) grid_events(step);
      for (const SinkRecord* r = records; r != records_end; ++r) {  // 2. logging
        if (r->log) {
          if (double* row = r->log->claim_row()) [[likely]] {
            row[0] = step.t;
            copy_row_values(r->values, r->count, row + 1);
            continue;
          }
          current_ = r->node;  // a write failure names the sink
          r->log->append(step.t, r->values);  // on file, or past the memory set aside: what record() does
          continue;
        }
        current_ = r->node;
        r->node->block->record(step);
      }
      logged_through_ = k;
      if (k < n) {
        for (const StepCall* c = updates; c != updates_end; ++c) {  // 3. update
          current_ = c->node;
          c->function(*c->block, step);
        }
        if (continuous) continuous->advance(k, step.t, t_start + static_cast<double>(k + 1) * dt);  // 4.
      }
    } else {
      general_step(k, step);
    }
    if (k == next_progress || (k == n && report_progress)) {  // the last step is always reported
      progress_(k, n);
      next_progress += progress_every;
    }
    // Asked to stop: after this step, whose logs are complete (one relaxed load per step).
    if (stop.requested()) [[unlikely]] {
      ++k;
      stopped_ = true;
      break;
    }
  }
}

// One step of loop() in general: blocks at several rates (each block's hit), enabled subsystems.
// Phase 1 decides, where each enabled subsystem starts, whether it runs this step; phases 2, 3
// and 4 follow that decision.
void Simulator::general_step(long k, const Step& step) {
  const long n = program_.steps();
  const double t_start = program_.t_start();
  const double dt = program_.dt();
  Node* const nodes = nodes_.data();
  const std::size_t count = nodes_.size();
  const bool all_base_rate = all_base_rate_;
  const auto gate = [this, &step](int g) { return open_gate(g, step); };
  const Group* const groups = groups_.data();
  const auto running = [groups](int g) { return groups[g].active; };
  const auto nothing = [](int) {};
  // 1. outputs, in execution order
  if (all_base_rate) {
    for_each_running(producers_, gate, nothing, [&](Node* node) {
      current_ = node;
      node->block->output(step);
    });
  } else {
    for (std::size_t i = 0; i < count; ++i) {  // every block's hit, for phases 2 and 3 as well
      Node& node = nodes[i];
      node.hit = node.countdown == 0;
      node.countdown = node.hit ? node.period - 1 : node.countdown - 1;
    }
    for_each_running(producers_, gate, nothing, [&](Node* node) {
      current_ = node;
      if (node->hit) node->block->output(step);
    });
  }
  if (continuous_) continuous_->major_outputs(step.t);
  if (locating_) grid_events(step);  // modes refreshed, crossings at the grid time
  // 2. logging
  for_each_running(sinks_, running, nothing, [&](Node* node) {
    current_ = node;
    if (all_base_rate || node->hit) node->block->record(step);
  });
  logged_through_ = k;
  // 3. update (the last step runs phases 1 and 2 only)
  if (k < n) {
    if (all_base_rate) {
      for_each_running(stateful_, running, nothing, [&](Node* node) {
        current_ = node;
        node->block->update(step);
      });
    } else {
      for_each_running(stateful_, running, nothing, [&](Node* node) {
        current_ = node;
        if (node->hit) node->block->update(step);
      });
    }
    // 4. integration over [t_k, t_{k+1}] (continuous time)
    if (continuous_) continuous_->advance(k, step.t, t_start + static_cast<double>(k + 1) * dt);
  }
}

const LogBook& Simulator::open_logs() {
  RunOptions in_memory;
  in_memory.keep_logs_in_memory = true;
  prepare(in_memory);
  return logs_;
}

RunResult Simulator::run(const RunOptions& options) {
  begin(options);
  if (options.save_at && options.save_at->step >= next_step_) {
    advance_to(options.save_at->step - 1);
    if (running_ && !pending_.failure && !stopped_) {
      try {
        options.save_at->save(operating_point());
      } catch (const Error& e) {
        pending_.failure = e;
      }
    }
  }
  advance_to(program_.steps());
  return end();
}

// docs/diagram-format.md#operating-points
int Simulator::state_size(int b) const {
  const ProgramBlock& pb = program_.blocks()[static_cast<std::size_t>(b)];
  int size = pb.state_size + pb.block->discrete_state_size();
  for (const Group& g : groups_)
    if (g.span.begin == b) ++size;
  return size;
}

OperatingPoint Simulator::operating_point() const {
  OperatingPoint op;
  op.step = next_step_;
  op.t = program_.time(next_step_);
  const auto& blocks = program_.blocks();
  op.states.resize(blocks.size());
  const double* x = program_.continuous_state().data();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    std::vector<double>& values = op.states[b];
    values.resize(static_cast<std::size_t>(state_size(static_cast<int>(b))));
    if (values.empty()) continue;
    const ProgramBlock& pb = blocks[b];
    std::copy(x + pb.state_offset, x + pb.state_offset + pb.state_size, values.begin());
    if (pb.block->discrete_state_size() > 0) pb.block->save_state(values.data() + pb.state_size);
    for (const Group& g : groups_)
      if (g.span.begin == static_cast<int>(b)) values.back() = g.active ? 1.0 : 0.0;
  }
  return op;
}

// Whether some block with outputs does not hit at step k though it has hit before (its output is
// then one from an earlier step); which one.
bool Simulator::held_at(long k, int* block) const {
  const auto& blocks = program_.blocks();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const ProgramBlock& pb = blocks[b];
    if (pb.period_steps == 1 || pb.block->output_count() == 0 || k <= pb.offset_steps) continue;
    if ((k - pb.offset_steps) % pb.period_steps != 0) {
      *block = static_cast<int>(b);
      return true;
    }
  }
  return false;
}

void Simulator::check_restart_step(long k, const Where& where) const {
  int b = 0;
  if (!held_at(k, &b)) return;
  const ProgramBlock& pb = program_.blocks()[static_cast<std::size_t>(b)];
  std::vector<std::string> times;
  int other = 0;
  for (long d = 1; d <= program_.steps() && times.empty(); ++d) {
    if (k - d >= 0 && !held_at(k - d, &other)) times.push_back(number_text(program_.time(k - d)));
    if (k + d <= program_.steps() && !held_at(k + d, &other)) times.push_back(number_text(program_.time(k + d)));
  }
  throw Error("a run cannot start at t = " + number_text(program_.time(k)) + " (step " + std::to_string(k) + "): '" +
                  pb.path + "' (" + pb.type + ", every " + std::to_string(pb.period_steps) +
                  " steps) does not hit there, and the output it holds from before is no state an operating point keeps",
              where,
              times.empty() ? "save at a time where every block with a sample_time hits"
                            : "save at a time where every block with a sample_time hits: t = " + join(times, " or "));
}

// Block by block, the states of an operating point, and the sample hits and subsystems' gates
// as the uninterrupted run has them at its step.
void Simulator::restore(const OperatingPoint& start) {
  const long k = start.step;
  if (k < 0 || k > program_.steps())
    throw Error("an operating point at step " + std::to_string(k) + ", outside the run's steps 0.." + std::to_string(program_.steps()));
  check_restart_step(k, Where{});
  auto& blocks = program_.blocks();
  double* x = program_.continuous_state().data();
  for (std::size_t b = 0; b < blocks.size() && b < start.states.size(); ++b) {
    const std::vector<double>& values = start.states[b];
    if (values.empty()) continue;
    const ProgramBlock& pb = blocks[b];
    if (static_cast<int>(values.size()) != state_size(static_cast<int>(b)))
      throw Error("the operating point has " + std::to_string(values.size()) + " values for '" + pb.path + "', whose state is " +
                  std::to_string(state_size(static_cast<int>(b))), pb.where());
    std::copy(values.begin(), values.begin() + pb.state_size, x + pb.state_offset);
    if (pb.block->discrete_state_size() > 0) pb.block->restore_state(values.data() + pb.state_size);
    for (Group& g : groups_)
      if (g.span.begin == static_cast<int>(b)) g.active = values.back() != 0;
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {  // the countdowns loop() leaves before step k
    const long p = nodes_[i].period, o = blocks[i].offset_steps;
    nodes_[i].countdown = k <= o ? o - k : p - 1 - (k - o - 1) % p;
  }
  if (continuous_) continuous_->reset(program_.time(k));
}

void Simulator::begin(const RunOptions& options) {
  options_ = options;
  pending_ = RunResult{};
  progress_ = options.progress;
  looping_ = {};
  stopped_ = false;
  prepare(options);
  first_step_ = 0;
  if (options.start) {
    restore(*options.start);
    first_step_ = options.start->step;
  }
  if (options.started) options.started(logs_);
  next_step_ = first_step_;
  logged_through_ = first_step_ - 1;
  running_ = true;
}

bool Simulator::advance_to(long last) {
  if (!running_ || pending_.failure || stopped_) return false;
  last = std::min(last, program_.steps());
  long k = next_step_;
  const auto started = std::chrono::steady_clock::now();
  static const StopRequest never;  // no test of a null pointer at every step
  try {
    loop(k, last, options_.stop ? *options_.stop : never);
  } catch (const Error& e) {
    // A block's run_failure names the block, the step and the time; add where it is written.
    pending_.failure = current_ ? e.with_where(program_.blocks()[current_ - nodes_.data()].where()) : e;
  } catch (const std::exception& e) {  // out of memory, say: in words, at the step and time
    pending_.failure = run_error(exception_text(e) + " at step " + std::to_string(k) + " (t = " + number_text(program_.time(k)) + ")",
                                 current_ ? program_.blocks()[current_ - nodes_.data()].where() : Where{});
  }
  looping_ += std::chrono::steady_clock::now() - started;
  next_step_ = pending_.failure ? k : std::max(k, next_step_);
  return !pending_.failure && !stopped_;
}

bool Simulator::advance_to(long last, const StopRequest& pause) {
  const StopRequest* const own = options_.stop;
  options_.stop = &pause;
  const bool went = advance_to(last);
  options_.stop = own;
  if (!went && stopped_ && !pending_.failure) {  // paused: the steps so far are whole, the run goes on
    stopped_ = false;
    return true;
  }
  return went;
}

RunResult Simulator::end() {
  RunResult result = std::move(pending_);
  pending_ = RunResult{};
  running_ = false;
  if (!result.failure) {
    result.completed = logged_through_ == program_.steps();
    result.stopped = !result.completed;
  }
  result.seconds = std::chrono::duration<double>(looping_).count();
  result.first_step = first_step_;
  result.steps_run = (result.completed ? program_.steps() + 1 : logged_through_ + 1) - first_step_;
  if (continuous_) result.derivative_evaluations = continuous_->evaluations();
  finish(result, result.completed ? program_.steps() : logged_through_, options_);
  return result;
}

namespace {

struct DeferredWork {
  const ProgramBlock* block;
  std::function<void()> work;
  std::optional<Error> failure;
  std::size_t files_begin = 0, files_end = 0;  // what its block said it wrote (RunResult::files)
};

// Each piece of work once, side by side: a thread per piece, up to two per processor (much of it
// is waiting for gnuplot, whose processes then share the processors).
void run_side_by_side(std::vector<DeferredWork>& deferred) {
  if (deferred.empty()) return;  // a rerun in memory: no thread, and no look at the processors (a file read)
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < deferred.size(); i = next++) {
      try {
        deferred[i].work();
      } catch (const Error& e) {
        deferred[i].failure = e;
      } catch (const std::exception& e) {
        deferred[i].failure = run_error(exception_text(e) + " while writing its files");
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(deferred.size(), 2 * std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

}  // namespace

void Simulator::finish(RunResult& result, long last_step, const RunOptions& options) {
  RunEnd end;
  end.completed = result.completed;
  end.last_step = last_step;
  end.out_dir = options.out_dir;
  end.files_written = &result.files;
  std::vector<DeferredWork> deferred;
  const ProgramBlock* finishing = nullptr;
  end.defer = [&](std::function<void()> work) { deferred.push_back({finishing, std::move(work), {}}); };
  // A file a block listed is taken off the list when writing it failed: the summary names only
  // what is on disk (docs/diagram-format.md#6-running-blockrun).
  std::vector<std::pair<std::size_t, std::size_t>> unwritten;  // [begin, end) of result.files
  const auto not_written = [&](std::size_t begin, std::size_t end_) { unwritten.emplace_back(begin, end_); };
  for (auto& b : program_.blocks()) {
    finishing = &b;
    const std::size_t files_before = result.files.size(), deferred_before = deferred.size();
    try {
      b.block->finish(end);
    } catch (const Error& e) {
      if (!result.failure) result.failure = e.with_where(b.where());
      result.completed = false;
      not_written(files_before, result.files.size());
    } catch (const std::exception& e) {  // out of memory while writing a log, say
      if (!result.failure) result.failure = run_error(exception_text(e) + " while writing its files").with_where(b.where());
      result.completed = false;
      not_written(files_before, result.files.size());
    }
    for (std::size_t d = deferred_before; d < deferred.size(); ++d) {
      deferred[d].files_begin = files_before;
      deferred[d].files_end = result.files.size();
    }
  }
  run_side_by_side(deferred);
  for (const DeferredWork& d : deferred)
    if (d.failure) {
      if (!result.failure) result.failure = d.failure->with_where(d.block->where());
      result.completed = false;
      not_written(d.files_begin, d.files_end);
    }
  if (!unwritten.empty()) {
    std::vector<bool> drop(result.files.size(), false);
    for (const auto& [begin, end_] : unwritten) std::fill(drop.begin() + begin, drop.begin() + end_, true);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < result.files.size(); ++i)
      if (!drop[i]) result.files[kept++] = std::move(result.files[i]);
    result.files.resize(kept);
  }
  result.events = events_.events();
  if (options.out_dir && !events_.empty()) {
    try {
      result.files.push_back(events_.write(*options.out_dir));
    } catch (const Error& e) {
      if (!result.failure) result.failure = e;
      result.completed = false;
    }
  }
  for (const auto& name : logs_.names()) {
    const Log& log = logs_.get(name);
    if (log.file()) result.files.push_back(*log.file());
    if (const auto& bad = log.first_non_finite())  // docs/diagram-format.md#output-files
      result.warnings.push_back(name + ": non-finite values from t = " + number_text(bad->t) + " on (first in column " +
                                log.labels()[bad->column] + ")");
  }
  try {
    logs_.close_all();  // the last of a log's buffer reaches its file here
  } catch (const Error& e) {
    if (!result.failure) result.failure = e;
    result.completed = false;
  }
}

// An evaluation for linearize and trim (docs/diagram-format.md#linearization-and-trim): phase 1
// and the derivatives at (t_k, x) in the present modes, everything put back after.
void Simulator::evaluate(long k, const double* x, double* xdot, const std::function<void()>& measure) {
  std::vector<double>& arena = program_.arena();
  std::vector<double>& state = program_.continuous_state();
  std::vector<double>& derivatives = program_.state_derivatives();
  const std::vector<double> arena_before = arena, state_before = state, derivatives_before = derivatives;
  const Node* const current_before = current_;
  std::copy(x, x + state.size(), state.begin());
  const Step step{k, program_.time(k), true, false, true};  // as a solver evaluation: no major-time tests
  Node* const nodes = nodes_.data();
  const Group* const groups = groups_.data();
  const auto running = [groups](int g) { return groups[g].active; };
  const auto nothing = [](int) {};
  const auto& blocks = program_.blocks();
  try {
    for_each_running(producers_, running, nothing, [&](Node* node) {
      current_ = node;
      node->block->output(step);
    });
    std::fill(derivatives.begin(), derivatives.end(), 0.0);  // a disabled subsystem's states are frozen
    std::vector<char> frozen(blocks.size(), 0);
    for (const Group& g : groups_)
      if (!g.active) std::fill(frozen.begin() + g.span.begin, frozen.begin() + g.span.end, 1);
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      if (blocks[i].state_size == 0 || frozen[i]) continue;
      current_ = &nodes[i];
      nodes[i].block->derivatives(step);
    }
    current_ = nullptr;
    std::copy(derivatives.begin(), derivatives.end(), xdot);
    if (measure) measure();
  } catch (const Error& e) {
    const Error located = current_ ? e.with_where(blocks[current_ - nodes].where()) : e;
    arena = arena_before;
    state = state_before;
    derivatives = derivatives_before;
    current_ = current_before;
    throw located;
  }
  arena = arena_before;
  state = state_before;
  derivatives = derivatives_before;
  current_ = current_before;
}

// One period of a discrete diagram for linearize (docs/diagram-format.md#linearization-and-trim):
// phases 1 and 3 of step k at the states x, in the present modes and gates, everything put back after.
void Simulator::evaluate_discrete(long k, const std::vector<int>& stateful, const double* x, double* x_next,
                                  const std::function<void()>& measure) {
  auto& blocks = program_.blocks();
  std::vector<double>& arena = program_.arena();
  const std::vector<double> arena_before = arena;
  std::vector<double> saved;  // every block's discrete state (its modes too), in block order
  for (const ProgramBlock& b : blocks) {
    const int size = b.block->discrete_state_size();
    if (size == 0) continue;
    saved.resize(saved.size() + static_cast<std::size_t>(size));
    b.block->save_state(saved.data() + saved.size() - size);
  }
  const Node* const current_before = current_;
  const auto put_back = [&] {
    arena = arena_before;
    const double* from = saved.data();
    for (ProgramBlock& b : blocks) {
      const int size = b.block->discrete_state_size();
      if (size == 0) continue;
      b.block->restore_state(from);
      from += size;
    }
    current_ = current_before;
  };
  Node* const nodes = nodes_.data();
  const Group* const groups = groups_.data();
  const auto running = [groups](int g) { return groups[g].active; };
  const auto nothing = [](int) {};
  const Step step{k, program_.time(k), true, false, false};
  try {
    const double* from = x;
    for (int b : stateful) {
      blocks[static_cast<std::size_t>(b)].block->restore_state(from);
      from += blocks[static_cast<std::size_t>(b)].block->discrete_state_size();
    }
    for_each_running(producers_, running, nothing, [&](Node* node) {
      current_ = node;
      node->block->output(step);
    });
    current_ = nullptr;
    if (measure) measure();
    for_each_running(stateful_, running, nothing, [&](Node* node) {
      current_ = node;
      node->block->update(step);
    });
    current_ = nullptr;
    double* to = x_next;
    for (int b : stateful) {
      blocks[static_cast<std::size_t>(b)].block->save_state(to);
      to += blocks[static_cast<std::size_t>(b)].block->discrete_state_size();
    }
  } catch (const Error& e) {
    const Error located = current_ ? e.with_where(blocks[static_cast<std::size_t>(current_ - nodes)].where()) : e;
    put_back();
    throw located;
  }
  put_back();
}

}  // namespace blockrun
