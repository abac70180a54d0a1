// The engine's own cost: a chain of 150 Gain/Sum/UnitDelay blocks (50 stages of
// s_i = g_{i-1} + d_i, g_i = 0.5 s_i, d_i = UnitDelay(g_i)) over 100,000 steps, with scalar and
// with 4-vector signals, reported as nanoseconds per block-step (counter "ns_per_block_step").
//
//   ./build/benchmarks/engine_benchmark
#include <benchmark/benchmark.h>

#include <string>

#include "blockrun.hpp"

using namespace blockrun;

namespace {

std::string chain_diagram(int stages, int width, long steps) {
  Json blocks = Json::array();
  Json links = Json::array();
  Json value = width == 1 ? Json(1.0) : Json(std::vector<double>(width, 1.0));
  blocks.push_back({{"name", "src"}, {"type", "Constant"}, {"params", {{"value", value}}}});
  std::string previous = "src";
  for (int i = 0; i < stages; ++i) {
    const std::string s = "s" + std::to_string(i), g = "g" + std::to_string(i), d = "d" + std::to_string(i);
    blocks.push_back({{"name", s}, {"type", "Sum"}, {"params", {{"signs", "++"}}}});
    blocks.push_back({{"name", g}, {"type", "Gain"}, {"params", {{"gain", 0.5}}}});
    Json initial = width == 1 ? Json(0.0) : Json(std::vector<double>(width, 0.0));
    blocks.push_back({{"name", d}, {"type", "UnitDelay"}, {"params", {{"initial", initial}}}});
    links.push_back({{"from", previous}, {"to", s + ".in1"}});
    links.push_back({{"from", d}, {"to", s + ".in2"}});
    links.push_back({{"from", s}, {"to", g}});
    links.push_back({{"from", g}, {"to", d}});
    previous = g;
  }
  Json diagram = {{"blockrun", 1},
                  {"name", "chain"},
                  {"simulation", {{"dt", 0.001}, {"t_final", 0.001 * static_cast<double>(steps - 1)}}},
                  {"blocks", blocks},
                  {"links", links}};
  return diagram.dump();
}

void BM_Chain(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const long steps = 100000;
  const Registry registry = standard_registry();
  auto model = load_diagram_text(chain_diagram(50, width, steps), "chain.json", registry);
  Simulator simulator(compile(*model, registry));
  const double block_steps = static_cast<double>(simulator.program().blocks().size()) * static_cast<double>(steps);
  for (auto _ : state) {
    RunResult result = simulator.run();
    if (!result.completed) state.SkipWithError("run failed");
    benchmark::ClobberMemory();
  }
  state.counters["blocks"] = static_cast<double>(simulator.program().blocks().size());
  state.counters["ns_per_block_step"] =
      benchmark::Counter(block_steps * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_Chain)->Arg(1)->Arg(4)->ArgName("width")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
