#include "engine/simulator.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

namespace blockrun {

// Phase 4 (spec 3.1): the continuous blocks as the solver sees them. x' at (tau, xi): the
// continuous-rate blocks that the derivatives depend on recompute their outputs at tau in the
// sorted order, then every block with continuous state writes its x'. Every other output holds
// its phase-1 value (a zero-order hold), so a solver that carries history restarts wherever one
// of those held values changed.
class Simulator::ContinuousPart final : public OdeSystem {
 public:
  explicit ContinuousPart(Simulator& sim) : sim_(sim) {
    const auto& blocks = sim.program_.blocks();
    const int n = static_cast<int>(blocks.size());
    std::vector<char> needed(n, 0);
    std::vector<int> pending;
    for (int b = 0; b < n; ++b) {
      if (blocks[b].state_size == 0) continue;
      integrated_.push_back(b);
      for (const auto& [src, port] : blocks[b].sources) pending.push_back(src);
    }
    // Back from the derivatives' inputs along feedthrough paths, through continuous-rate blocks.
    while (!pending.empty()) {
      const int b = pending.back();
      pending.pop_back();
      const ProgramBlock& pb = blocks[b];
      if (needed[b] || !pb.continuous_rate || pb.block->is_piecewise_constant()) continue;
      needed[b] = 1;
      for (int i = 0; i < pb.block->input_count(); ++i)
        if (pb.block->input_port(i).feedthrough) pending.push_back(pb.sources[i].first);
    }
    for (int b = 0; b < n; ++b)
      if (needed[b] && blocks[b].block->output_count() > 0) recomputed_.push_back(b);
    // The held outputs that the recomputed and integrated blocks read.
    std::vector<char> seen(n, 0);
    auto hold = [&](int b) {
      for (const auto& [src, port] : blocks[b].sources) {
        if (needed[src] || seen[src]) continue;
        seen[src] = 1;
        for (int o = 0; o < blocks[src].block->output_count(); ++o) {
          held_.emplace_back(BlockAccess::output_data(*blocks[src].block, o),
                             BlockAccess::output_elements(*blocks[src].block, o));
        }
      }
    };
    for (int b : recomputed_) hold(b);
    for (int b : integrated_) hold(b);
    std::size_t total = 0;
    for (const auto& h : held_) total += static_cast<std::size_t>(h.second);
    held_values_.assign(total, 0.0);
    solver_ = make_solver(sim.program_.solver());
  }

  int size() const override { return static_cast<int>(sim_.program_.continuous_state().size()); }
  double* state() override { return sim_.program_.continuous_state().data(); }

  void reset(double t0) {
    solver_->reset(*this, t0);
    restart_ = true;
  }

  void derivatives(double t, const double* x, double* xdot) override {
    double* const state = this->state();
    const int n = size();
    if (x != state) std::copy(x, x + n, state);
    const Step step{k_, t};
    Node* const nodes = sim_.nodes_.data();
    for (int i : recomputed_) {
      sim_.current_ = &nodes[i];
      nodes[i].block->output(step);
    }
    const auto& blocks = sim_.program_.blocks();
    const double* dx = sim_.program_.state_derivatives().data();
    for (int i : integrated_) {
      sim_.current_ = &nodes[i];
      nodes[i].block->derivatives(step);
      const ProgramBlock& b = blocks[i];
      for (int j = b.state_offset; j < b.state_offset + b.state_size; ++j)
        if (!std::isfinite(dx[j])) not_finite(step, b, j - b.state_offset, dx[j]);
    }
    sim_.current_ = nullptr;  // a solver's own failure names no block
    if (xdot != dx) std::copy(dx, dx + n, xdot);
  }

  // Phase 4 of step k: the continuous states from t_k to t_{k+1}.
  void advance(long k, double t, double t_next) {
    k_ = k;
    bool changed = restart_;
    double* snapshot = held_values_.data();
    for (const auto& [data, count] : held_) {
      if (std::memcmp(snapshot, data, sizeof(double) * static_cast<std::size_t>(count)) != 0) {
        std::memcpy(snapshot, data, sizeof(double) * static_cast<std::size_t>(count));
        changed = true;
      }
      snapshot += count;
    }
    sim_.current_ = nullptr;
    solver_->advance(t, t_next, changed);
    bool moved = false;
    Node* const nodes = sim_.nodes_.data();
    for (int i : integrated_) moved = nodes[i].block->project_state() || moved;
    restart_ = moved;
  }

  long evaluations() const { return solver_->evaluations(); }

 private:
  [[noreturn]] void not_finite(const Step& step, const ProgramBlock& b, int element, double value) const {
    char text[160];
    std::snprintf(text, sizeof text, "the derivative of state %d is %s at step %ld (t = %.17g)", element + 1,
                  std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf", step.k, step.t);
    Where where = b.where;
    throw run_error(std::string(text) + ": not finite", where);
  }

  Simulator& sim_;
  std::vector<int> recomputed_;   // in the sorted order
  std::vector<int> integrated_;   // the blocks with continuous state
  std::vector<std::pair<const double*, int>> held_;  // held outputs the continuous part reads
  std::vector<double> held_values_;                  // their values at the last interval
  std::unique_ptr<Solver> solver_;
  long k_ = 0;
  bool restart_ = true;
};

Simulator::~Simulator() = default;

Simulator::Simulator(Program program) : program_(std::move(program)) {
  for (auto& b : program_.blocks()) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back({b.block.get(), b.period_steps, b.offset_steps, false});
    if (b.block->output_count() > 0) producers_.push_back(index);
    if (b.block->is_sink()) sinks_.push_back(index);
    if (b.block->has_state()) stateful_.push_back(index);
    if (b.period_steps != 1) all_base_rate_ = false;
  }
  if (!program_.continuous_state().empty()) continuous_ = std::make_unique<ContinuousPart>(*this);
}

void Simulator::prepare(const RunOptions& options) {
  logs_.clear();
  std::fill(program_.arena().begin(), program_.arena().end(), 0.0);
  std::fill(program_.continuous_state().begin(), program_.continuous_state().end(), 0.0);
  if (options.out_dir) std::filesystem::create_directories(*options.out_dir);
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
    try {
      b.block->start(setup);
    } catch (const Error& e) {
      throw e.with_where(b.where);
    }
  }
  if (continuous_) continuous_->reset(program_.t_start());
}

void Simulator::loop(long& k) {
  const long n = program_.steps();
  const double t_start = program_.t_start();
  const double dt = program_.dt();
  const long progress_every = std::max(1L, n / 200);
  const bool report_progress = static_cast<bool>(progress_);
  long next_progress = report_progress ? 0 : n + 1;
  Node* const nodes = nodes_.data();
  const std::size_t count = nodes_.size();

  for (; k <= n; ++k) {
    const Step step{k, t_start + static_cast<double>(k) * dt};
    // 1. outputs, in execution order
    if (all_base_rate_) {
      for (int i : producers_) {
        current_ = &nodes[i];
        nodes[i].block->output(step);
      }
    } else {
      for (std::size_t i = 0; i < count; ++i) {  // every block's hit, for phases 2 and 3 as well
        Node& node = nodes[i];
        node.hit = node.countdown == 0;
        node.countdown = node.hit ? node.period - 1 : node.countdown - 1;
      }
      for (int i : producers_) {
        current_ = &nodes[i];
        if (nodes[i].hit) nodes[i].block->output(step);
      }
    }
    // 2. logging
    for (int i : sinks_) {
      current_ = &nodes[i];
      if (all_base_rate_ || nodes[i].hit) nodes[i].block->record(step);
    }
    logged_through_ = k;
    // 3. update (the last step runs phases 1 and 2 only)
    if (k < n) {
      for (int i : stateful_) {
        current_ = &nodes[i];
        if (all_base_rate_ || nodes[i].hit) nodes[i].block->update(step);
      }
      // 4. integration over [t_k, t_{k+1}] (continuous time)
      if (continuous_) continuous_->advance(k, step.t, t_start + static_cast<double>(k + 1) * dt);
    }
    if (k == next_progress || (k == n && report_progress)) {  // the last step is always reported
      progress_(k, n);
      next_progress += progress_every;
    }
  }
}

RunResult Simulator::run(const RunOptions& options) {
  RunResult result;
  progress_ = options.progress;
  prepare(options);
  long k = 0;
  logged_through_ = -1;
  const auto started = std::chrono::steady_clock::now();
  try {
    loop(k);
    result.completed = true;
  } catch (const Error& e) {
    // A block's run_failure names the block, the step and the time; add where it is written.
    result.failure = current_ ? e.with_where(program_.blocks()[current_ - nodes_.data()].where) : e;
  } catch (const std::exception& e) {
    result.failure = run_error(std::string(e.what()) + " at step " + std::to_string(k) + " (t = " +
                                   std::to_string(program_.time(k)) + ")",
                               current_ ? program_.blocks()[current_ - nodes_.data()].where : Where{});
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  result.steps_run = result.completed ? program_.steps() + 1 : logged_through_ + 1;
  if (continuous_) result.derivative_evaluations = continuous_->evaluations();
  finish(result, result.completed ? program_.steps() : logged_through_, options);
  return result;
}

namespace {

struct DeferredWork {
  const ProgramBlock* block;
  std::function<void()> work;
  std::optional<Error> failure;
};

// Each piece of work once, side by side: a thread per piece, up to two per processor (much of it
// is waiting for gnuplot, whose processes then share the processors).
void run_side_by_side(std::vector<DeferredWork>& deferred) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < deferred.size(); i = next++) {
      try {
        deferred[i].work();
      } catch (const Error& e) {
        deferred[i].failure = e;
      } catch (const std::exception& e) {
        deferred[i].failure = Error(e.what());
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
  for (auto& b : program_.blocks()) {
    finishing = &b;
    try {
      b.block->finish(end);
    } catch (const Error& e) {
      if (!result.failure) result.failure = e.with_where(b.where);
      result.completed = false;
    }
  }
  run_side_by_side(deferred);
  for (const DeferredWork& d : deferred)
    if (d.failure) {
      if (!result.failure) result.failure = d.failure->with_where(d.block->where);
      result.completed = false;
    }
  for (const auto& name : logs_.names()) {
    const Log& log = logs_.get(name);
    if (log.file()) result.files.push_back(*log.file());
  }
  logs_.close_all();
}

}  // namespace blockrun
