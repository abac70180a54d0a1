// The cost of loading a trajectory into FromWorkspace: 100,000 rows of [t, 8 values] (a
// circle.csv-like file, 17 significant digits in the CSV) from a CSV file, a level-5 MAT-file,
// a level-7 one (compressed) and a level-7.3 one (HDF5), all [t, u] matrices. Each iteration
// builds the block (opens, parses, checks every row), as compiling a diagram does.
//
//   ./build/benchmarks/matfile_benchmark
#include <benchmark/benchmark.h>
#include <matio.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "blockrun.hpp"
#include "engine/io/csv.hpp"
#include "engine/testing/block_harness.hpp"

using namespace blockrun;
namespace fs = std::filesystem;

namespace {

constexpr Eigen::Index kRows = 100000;

const fs::path& folder() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "blockrun_matfile_benchmark";
    fs::create_directories(d);
    Eigen::MatrixXd m(kRows, 9);
    for (Eigen::Index i = 0; i < kRows; ++i) {
      const double t = 0.002 * static_cast<double>(i);
      m(i, 0) = t;
      for (int j = 1; j < 9; ++j) m(i, j) = std::sin(0.7 * j * t + j) * (1 + 0.1 * j);
    }
    std::ofstream csv(d / "traj.csv");
    csv << "t,a,b,c,d,e,f,g,h\n";
    for (Eigen::Index i = 0; i < kRows; ++i) {
      for (int j = 0; j < 9; ++j) csv << (j ? "," : "") << blockrun::csv_number(m(i, j));
      csv << '\n';
    }
    const std::pair<const char*, std::pair<mat_ft, matio_compression>> levels[] = {
        {"v5.mat", {MAT_FT_MAT5, MAT_COMPRESSION_NONE}},
        {"v7.mat", {MAT_FT_MAT5, MAT_COMPRESSION_ZLIB}},
        {"v73.mat", {MAT_FT_MAT73, MAT_COMPRESSION_NONE}}};
    for (const auto& [name, level] : levels) {
      mat_t* mat = Mat_CreateVer((d / name).c_str(), nullptr, level.first);
      std::size_t dims[2] = {static_cast<std::size_t>(kRows), 9};
      matvar_t* v = Mat_VarCreate("traj", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, m.data(), 0);
      Mat_VarWrite(mat, v, level.second);
      Mat_VarFree(v);
      Mat_Close(mat);
    }
    return d;
  }();
  return dir;
}

void BM_LoadTrajectory(benchmark::State& state) {
  static const char* const files[] = {"traj.csv", "v5.mat", "v7.mat", "v73.mat"};
  const std::string file = (folder() / files[state.range(0)]).string();
  state.SetLabel(files[state.range(0)]);
  const Registry registry = standard_registry();
  for (auto _ : state) {
    BlockHarness h(registry, "FromWorkspace", {{"file", file}}, {});
    benchmark::DoNotOptimize(h.output_size());
  }
  state.counters["bytes"] = static_cast<double>(fs::file_size(file));
  state.counters["ns_per_row"] = benchmark::Counter(static_cast<double>(kRows) * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_LoadTrajectory)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
