#include "engine/simulator.hpp"

#include <algorithm>
#include <chrono>

namespace blockrun {

Simulator::Simulator(Program program) : program_(std::move(program)) {
  for (auto& b : program_.blocks()) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back({b.block.get(), b.period_steps, b.offset_steps, false});
    if (b.block->output_count() > 0) producers_.push_back(index);
    if (b.block->is_sink()) sinks_.push_back(index);
    if (b.block->has_state()) stateful_.push_back(index);
    if (b.period_steps != 1) all_base_rate_ = false;
  }
}

void Simulator::prepare(const RunOptions& options) {
  logs_.clear();
  std::fill(program_.arena().begin(), program_.arena().end(), 0.0);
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
    setup.logs = &logs_;
    setup.keep_logs_in_memory = options.keep_logs_in_memory.value_or(!options.out_dir);
    setup.log_format = options.log_format;
    try {
      b.block->start(setup);
    } catch (const Error& e) {
      throw e.with_where(b.where);
    }
  }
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
    // 3. update (the last step runs phases 1 and 2 only)
    if (k < n) {
      for (int i : stateful_) {
        current_ = &nodes[i];
        if (all_base_rate_ || nodes[i].hit) nodes[i].block->update(step);
      }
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
  const auto started = std::chrono::steady_clock::now();
  try {
    loop(k);
    result.completed = true;
  } catch (const Error& e) {
    // A block's run_failure names the block, the step and the time; add where it is written.
    result.failure = current_ ? e.with_where(program_.blocks()[current_ - nodes_.data()].where) : e;
  } catch (const std::exception& e) {
    const ProgramBlock& b = program_.blocks()[current_ - nodes_.data()];
    result.failure = run_error(std::string(e.what()) + " at step " + std::to_string(k) + " (t = " +
                                   std::to_string(program_.time(k)) + ")",
                               b.where);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  result.steps_run = result.completed ? program_.steps() + 1 : k;
  finish(result, result.completed ? program_.steps() : k - 1, options);
  return result;
}

void Simulator::finish(RunResult& result, long last_step, const RunOptions& options) {
  RunEnd end;
  end.completed = result.completed;
  end.last_step = last_step;
  end.out_dir = options.out_dir;
  end.files_written = &result.files;
  for (auto& b : program_.blocks()) {
    try {
      b.block->finish(end);
    } catch (const Error& e) {
      if (!result.failure) result.failure = e.with_where(b.where);
      result.completed = false;
    }
  }
  for (const auto& name : logs_.names()) {
    const Log& log = logs_.get(name);
    if (log.file()) result.files.push_back(*log.file());
  }
  logs_.close_all();
}

}  // namespace blockrun
