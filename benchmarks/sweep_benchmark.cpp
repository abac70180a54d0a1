// Sweeps (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram) of the SCARA Jacobian-transpose diagram (Part 1: 5,001 steps, dt = 1 ms):
//  - what one case costs beyond its step loop: re-set the thread's compiled diagram with its
//    overrides (or compile it, as sweeps did before), reduce its logs (goal <= 15 us);
//  - the speed-up of 2 jobs over 1 (goal >= 1.8x on a 2-core machine);
//  - the throughput of a 10,000-case sweep against the ideal cases x step loop / cores
//    (counter "vs_ideal", goal <= 1.25).
//
//   ./build-bench/benchmarks/sweep_benchmark
//   ./build-bench/benchmarks/sweep_benchmark --benchmark_filter=10k   # the 10,000 cases alone
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "blockrun.hpp"
#include "engine/analysis/sweep.hpp"

using namespace blockrun;
namespace fs = std::filesystem;

namespace {

const Registry& registry() {
  static const Registry r = standard_registry();
  return r;
}

// A sweep of `cases` SCARA runs: K over a grid of 4, q0 drawn around the path's start.
std::string sweep_file(long cases) {
  const fs::path file = fs::temp_directory_path() / ("blockrun_sweep_benchmark_" + std::to_string(cases) + ".json");
  std::ofstream(file) << R"({"blockrun_sweep": 1, "diagram": ")" BLOCKRUN_SOURCE_DIR R"(/diagrams/scara/jacobian_transpose.json",
    "grid": {"K": [150, 200, 250, 300]},
    "random": {"cases": )" << cases / 4 << R"(, "seed": 1,
      "params": {"q0": {"uniform": [[0.9, -1.0, 0.55, -0.05], [1.0, -0.9, 0.65, 0.05]]}}},
    "metrics": {"e_max": {"log": "log_error", "reduce": "max_norm", "columns": ["ex", "ey", "ez"]},
                "e_rms": {"log": "log_error", "reduce": "rms_norm", "columns": ["ex", "ey", "ez"]},
                "q4_last": {"log": "log_q", "reduce": "final", "columns": ["q4"]}}})";
  return file.string();
}

const Sweep& sweep_of(long cases) {
  static std::map<long, Sweep> sweeps;
  if (!sweeps.count(cases)) sweeps.emplace(cases, Sweep::load(sweep_file(cases), registry()));
  return sweeps.at(cases);
}

RunOptions in_memory() {
  RunOptions run;
  run.keep_logs_in_memory = true;
  run.pictures = false;
  return run;
}

// The step loop alone: one compiled program run again and again.
void BM_ScaraStepLoop(benchmark::State& state) {
  const Sweep& sweep = sweep_of(400);
  Simulator simulator(compile(sweep.diagram(), registry(), sweep.compile_options(0)));
  for (auto _ : state) {
    RunResult r = simulator.run(in_memory());
    benchmark::DoNotOptimize(r.steps_run);
  }
}
BENCHMARK(BM_ScaraStepLoop)->Unit(benchmark::kMicrosecond);

// A whole case as a sweep's thread runs it: the thread's compiled diagram re-set with its
// overrides and seed, run (in the log memory of the thread's previous case), reduced.
void BM_ScaraCase(benchmark::State& state) {
  const Sweep& sweep = sweep_of(400);
  long i = 0;
  SweepWorker worker;
  for (auto _ : state) {
    CaseResult r = sweep.run_case(i++ % sweep.cases(), {}, worker);
    if (!r.ok) state.SkipWithError(r.message.c_str());
  }
  state.counters["compiles"] = static_cast<double>(worker.compiles());
}
BENCHMARK(BM_ScaraCase)->Unit(benchmark::kMicrosecond);

// The same compiling every case (as sweeps did before a thread kept its compiled diagram).
void BM_ScaraCaseCompiled(benchmark::State& state) {
  const Sweep& sweep = sweep_of(400);
  long i = 0;
  LogBook logs;
  for (auto _ : state) {
    CaseResult r = sweep.run_case(i++ % sweep.cases(), {}, logs);
    if (!r.ok) state.SkipWithError(r.message.c_str());
  }
}
BENCHMARK(BM_ScaraCaseCompiled)->Unit(benchmark::kMicrosecond);

// Re-setting a compiled diagram with a case's overrides and seed, the part of BM_ScaraCase that
// replaces compiling.
void BM_ScaraSetParameters(benchmark::State& state) {
  const Sweep& sweep = sweep_of(400);
  Simulator simulator(compile(sweep.diagram(), registry(), sweep.compile_options(0)));
  long i = 0;
  for (auto _ : state) simulator.set_parameters(sweep.diagram(), registry(), sweep.compile_options(i++ % sweep.cases()));
}
BENCHMARK(BM_ScaraSetParameters)->Unit(benchmark::kMicrosecond);

// What a case does beyond its step loop, without the loop: its overrides and seed made, the
// thread's compiled diagram re-set with them, and its logs (those of a run made once) reduced.
// Against BM_ScaraCase - BM_ScaraStepLoop, the same figure without two noisy timings' difference.
void BM_ScaraCaseBeyondItsLoop(benchmark::State& state) {
  const Sweep& sweep = sweep_of(400);
  Simulator simulator(compile(sweep.diagram(), registry(), sweep.compile_options(0)));
  simulator.run(in_memory());
  long i = 0;
  for (auto _ : state) {
    simulator.set_parameters(sweep.diagram(), registry(), sweep.compile_options(i++ % sweep.cases()));
    benchmark::DoNotOptimize(sweep.reduce(simulator.logs()));
  }
}
BENCHMARK(BM_ScaraCaseBeyondItsLoop)->Unit(benchmark::kMicrosecond);

// The parts of a case beyond the loop, one by one.
void BM_ScaraCompile(benchmark::State& state) {
  const Sweep& sweep = sweep_of(400);
  long i = 0;
  for (auto _ : state) {
    Simulator simulator(compile(sweep.diagram(), registry(), sweep.compile_options(i++ % sweep.cases())));
    benchmark::DoNotOptimize(&simulator);
  }
}
BENCHMARK(BM_ScaraCompile)->Unit(benchmark::kMicrosecond);

void BM_ScaraReduce(benchmark::State& state) {
  const Sweep& sweep = sweep_of(400);
  Simulator simulator(compile(sweep.diagram(), registry(), sweep.compile_options(0)));
  simulator.run(in_memory());
  for (auto _ : state) benchmark::DoNotOptimize(sweep.reduce(simulator.logs()));
}
BENCHMARK(BM_ScaraReduce)->Unit(benchmark::kMicrosecond);

// 400 cases on 1 and 2 threads: cases per second (the speed-up is the ratio of the two).
void BM_ScaraSweep(benchmark::State& state) {
  const Sweep& sweep = sweep_of(400);
  SweepOptions options;
  options.jobs = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(run_sweep(sweep, options).size());
  state.counters["cases_per_s"] =
      benchmark::Counter(static_cast<double>(sweep.cases()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ScaraSweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// 10,000 cases on every core, against cases x (the step loop's median time) / cores.
void BM_ScaraSweep10k(benchmark::State& state) {
  const Sweep& sweep = sweep_of(10000);
  Simulator simulator(compile(sweep.diagram(), registry(), sweep.compile_options(0)));
  std::vector<double> loops;
  for (int k = 0; k < 41; ++k) loops.push_back(simulator.run(in_memory()).seconds);
  std::nth_element(loops.begin(), loops.begin() + 20, loops.end());
  const double loop = loops[20];
  const int cores = machine_cores();
  double seconds = 0;
  for (auto _ : state) {
    const auto started = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(run_sweep(sweep).size());
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  const double ideal = static_cast<double>(sweep.cases()) * loop / cores;
  state.counters["cases_per_s"] = static_cast<double>(sweep.cases()) / seconds;
  state.counters["loop_us"] = loop * 1e6;
  state.counters["ideal_s"] = ideal;
  state.counters["vs_ideal"] = seconds / ideal;
  state.counters["cores"] = cores;
}
BENCHMARK(BM_ScaraSweep10k)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
