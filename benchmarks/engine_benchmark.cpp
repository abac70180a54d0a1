// The engine's own cost: a chain of 150 Gain/Sum/UnitDelay blocks (50 stages of
// s_i = g_{i-1} + d_i, g_i = 0.5 s_i, d_i = UnitDelay(g_i)) over 100,000 steps, with scalar and
// with 4-vector signals, reported as nanoseconds per block-step (counter "ns_per_block_step").
// BM_AlgebraicLoop: a solved loop's cost per evaluation (docs/diagram-format.md#algebraic-loops),
// y = 3 (u - y) over 100,000 steps, counter "ns_per_step": the loop solved with u constant (one
// evaluation of the loop's blocks per step), with u = t (a Newton step each step), and the same
// blocks with the loop broken by a UnitDelay (no solve): the differences are the loop's cost.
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

// u -> e = u - y -> y = 3 e, y fed back to e directly (solved) or through a UnitDelay.
std::string loop_diagram(const std::string& source, bool solved, long steps) {
  Json blocks = Json::array();
  blocks.push_back(source == "clock" ? Json{{"name", "u"}, {"type", "Clock"}}
                                     : Json{{"name", "u"}, {"type", "Constant"}, {"params", {{"value", 2.0}}}});
  blocks.push_back({{"name", "e"}, {"type", "Sum"}, {"params", {{"signs", "+-"}}}});
  blocks.push_back({{"name", "y"}, {"type", "Gain"}, {"params", {{"gain", 3.0}}}});
  Json links = {{{"from", "u"}, {"to", "e.in1"}}, {{"from", "e"}, {"to", "y"}}};
  if (solved) {
    links.push_back({{"from", "y"}, {"to", "e.in2"}});
  } else {
    blocks.push_back({{"name", "d"}, {"type", "UnitDelay"}});
    links.push_back({{"from", "y"}, {"to", "d"}});
    links.push_back({{"from", "d"}, {"to", "e.in2"}});
  }
  Json simulation = {{"dt", 0.001}, {"t_final", 0.001 * static_cast<double>(steps - 1)}};
  if (solved) simulation["algebraic_loops"] = "solve";
  return Json{{"blockrun", 1}, {"name", "loop"}, {"simulation", simulation}, {"blocks", blocks}, {"links", links}}.dump();
}

// range(0): 0 the loop solved with u constant, 1 solved with u = t, 2 u = t and a UnitDelay instead.
void BM_AlgebraicLoop(benchmark::State& state) {
  const long steps = 100000;
  const int kind = static_cast<int>(state.range(0));
  const Registry registry = standard_registry();
  auto model = load_diagram_text(loop_diagram(kind == 0 ? "constant" : "clock", kind < 2, steps), "loop.json", registry);
  Simulator simulator(compile(*model, registry));
  for (auto _ : state) {
    RunResult result = simulator.run();
    if (!result.completed) state.SkipWithError("run failed");
    benchmark::ClobberMemory();
  }
  state.SetLabel(kind == 0 ? "solved, u constant" : kind == 1 ? "solved, u = t" : "UnitDelay, u = t");
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(steps) * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_AlgebraicLoop)->Arg(0)->Arg(1)->Arg(2)->ArgName("kind")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Chain)->Arg(1)->Arg(4)->ArgName("width")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
