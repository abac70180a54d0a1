// Load + compile time of large generated diagrams (benchmarks/large_diagrams.hpp), 1k to 100k
// blocks, with the fitted complexity. t_final is 0, so the run itself is one step and not timed.
//
//   build/benchmarks/compile_benchmark
//   build/benchmarks/compile_benchmark --write=chain,10000,chain10k.json   # the diagram as a file,
//       for timing the whole process: blockrun chain10k.json --out DIR
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "benchmarks/large_diagrams.hpp"
#include "blockrun.hpp"

using namespace blockrun;

namespace {

template <std::string (*make)(int)>
void BM_LoadCompile(benchmark::State& state) {
  const int blocks = static_cast<int>(state.range(0));
  const std::string text = make(blocks);
  const Registry registry = standard_registry();
  std::size_t flat = 0;
  for (auto _ : state) {
    auto model = load_diagram_text(text, "large.json", registry);
    Program program = compile(*model, registry);
    flat = program.blocks().size();
    benchmark::DoNotOptimize(flat);
  }
  state.counters["blocks"] = static_cast<double>(flat);
  state.SetComplexityN(static_cast<int64_t>(flat));
}

std::string chain(int n) { return bench::chain_diagram(n); }
std::string random_dag(int n) { return bench::random_diagram(n); }

BENCHMARK(BM_LoadCompile<chain>)->Name("BM_LoadCompile/chain")->RangeMultiplier(10)->Range(1000, 100000)
    ->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK(BM_LoadCompile<random_dag>)->Name("BM_LoadCompile/random_dag")->RangeMultiplier(10)->Range(1000, 100000)
    ->Unit(benchmark::kMillisecond)->Complexity();

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--write=", 0) != 0) continue;
    const std::string spec = arg.substr(8);  // shape,blocks,path
    const auto c1 = spec.find(','), c2 = spec.find(',', c1 + 1);
    if (c1 == std::string::npos || c2 == std::string::npos) {
      std::cerr << "usage: --write=chain|random,BLOCKS,PATH\n";
      return 2;
    }
    const std::string shape = spec.substr(0, c1);
    const int blocks = std::stoi(spec.substr(c1 + 1, c2 - c1 - 1));
    std::ofstream(spec.substr(c2 + 1)) << (shape == "chain" ? bench::chain_diagram(blocks) : bench::random_diagram(blocks));
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
