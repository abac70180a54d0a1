// Sweeps (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram, docs/sweeps.md): one diagram run for many parameter sets (a grid, random
// draws, or both), each run reduced to one row of figures.
//
//   Sweep sweep = Sweep::load("diagrams/sweeps/scara_transpose_K.json", registry);
//   std::vector<CaseResult> rows = run_sweep(sweep, {.jobs = 2});
//   write_sweep_results(sweep, rows, "out/sweep");
//
// The sweep file and its diagram (with every data file and robot) are read and checked once; each
// thread compiles the loaded diagram once and re-sets it with each case's own parameters and seed
// (compiling again for a case whose values change a size), runs it with its logs in memory and
// reduces them. Case i's parameters and seed are a pure function of the sweep file and
// i, so results do not depend on how many threads, shards or processes share the work.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/error.hpp"
#include "engine/load/diagram.hpp"
#include "engine/params.hpp"
#include "engine/compile/program.hpp"
#include "engine/registry.hpp"
#include "engine/run/stop_request.hpp"

namespace blockrun {

// True when an MPI launcher (mpirun, mpiexec, Slurm's srun) started this process: one of the
// launchers' environment variables is set. Said without MPI, so a build without it can refuse.
bool launched_by_mpi();

class LogBook;
class Simulator;
struct RunOptions;
class SweepJournal;

// What one of a sweep's threads keeps from case to case: the diagram compiled once and re-set
// with each case's parameters and seed (Simulator::set_parameters), compiled again only for a case
// whose values change a size; and with it its logs' memory.
class SweepWorker {
 public:
  SweepWorker();
  ~SweepWorker();
  SweepWorker(const SweepWorker&) = delete;
  SweepWorker& operator=(const SweepWorker&) = delete;
  long compiles() const { return compiles_; }  // how many cases compiled (the rest were re-set)

 private:
  friend class Sweep;
  std::unique_ptr<Simulator> simulator_;
  long compiles_ = 0;
};

// How a metric reduces its columns over a log's rows (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram).
enum class Reduction {
  Final,      // one column: its last value
  Max,        // over every value of the chosen columns
  Min,
  Mean,
  MaxAbs,
  Rms,
  FinalNorm,  // of each row's Euclidean norm over the chosen columns: the last,
  MaxNorm,    // the largest,
  RmsNorm,    // the root mean square
};

// One figure of every case: a reduction of some columns of one sink's log.
struct SweepMetric {
  std::string name;
  std::string log;                   // the sink's path joined by dots
  std::vector<std::string> columns;  // the log's labels to use (empty: all of them)
  Reduction reduce = Reduction::Final;
  Where where;                       // where the metric is written
};

// A parameter drawn at random for every case, element by element.
struct SweepDistribution {
  std::string name;
  enum class Kind { Uniform, Normal } kind = Kind::Uniform;
  std::vector<double> a, b;  // low and high, or mean and std, one per element
  bool vector = false;       // written as arrays: the value is an array even with one element
};

// A diagram parameter with the values the grid takes it through.
struct SweepGridParameter {
  std::string name;
  std::vector<Json> values;  // each as `--set NAME=VALUE` takes it
};

// What case i runs with.
struct SweepCase {
  long index = 0;
  std::uint64_t seed = 0;  // the run's seed (simulation.seed, `blockrun --seed`)
  std::vector<std::pair<std::string, Json>> parameters;  // the grid's, then the random ones
};

// What case i gave.
struct CaseResult {
  long index = -1;
  bool ok = false;
  std::vector<double> metrics;  // one per metric, in order (empty when the case failed)
  std::string message;          // why it failed, on one line
  double seconds = 0;           // compile, run and reduce
  std::string worker;           // who ran it ("0" a thread; "2.1" process 2's thread 1), for timings.csv
  // Its run was asked to stop midway (a StopRequest): not a result, so neither kept nor journaled.
  bool stopped = false;
  // Its results.csv line (Sweep::row) once made: the journal makes it as the case ends, and
  // results.csv then takes it as it is rather than making it again.
  std::string row;
};

class Sweep {
 public:
  // Reads and checks the sweep file and loads its diagram. Refuses (Error, exit 2), before any case
  // runs: an unknown key, a parameter the diagram lacks, a bad distribution or grid value, arrays
  // of different sizes, a metric naming no sink or no column, an unknown reduction.
  static Sweep load(const std::string& path, const Registry& registry);

  const std::string& file() const { return file_; }
  const std::string& name() const { return name_; }  // the sweep file's name without .json
  const Diagram& diagram() const { return *diagram_; }
  const std::vector<SweepGridParameter>& grid() const { return grid_; }
  const std::vector<SweepDistribution>& random() const { return random_; }
  long draws_per_point() const { return draws_; }  // random.cases (1 without `random`)
  const std::vector<SweepMetric>& metrics() const { return metrics_; }
  bool keep_logs() const { return keep_logs_; }
  long cases() const { return points_ * draws_; }

  // Case i's parameters and seed.
  SweepCase case_at(long i) const;
  // What `blockrun DIAGRAM.json --seed <seed> --set ...` compiles case i with.
  CompileOptions compile_options(long i) const;

  // Runs case i: compiles the diagram with its parameters and seed, runs it (its logs in memory,
  // and under logs_dir too when given) and reduces the logs. Thread-safe: cases may run side by
  // side. A case that fails (refused parameters, a failure midway) is a result, not an exception.
  CaseResult run_case(long i, const std::optional<std::filesystem::path>& logs_dir = {}) const;
  // The same, with `logs` the logs of the thread's previous case: their memory is reused, and
  // this case's logs are left there for the next.
  CaseResult run_case(long i, const std::optional<std::filesystem::path>& logs_dir, LogBook& logs,
                      const StopRequest* stop = nullptr) const;
  // The same on `worker`'s compiled diagram, re-set with case i's parameters and seed (the run is
  // that of a fresh compile, bit for bit), compiled anew when they change a size: what a sweep's
  // thread runs.
  CaseResult run_case(long i, const std::optional<std::filesystem::path>& logs_dir, SweepWorker& worker,
                      const StopRequest* stop = nullptr) const;

  // results.csv: `case,seed,<parameters>,<metrics>,status,message`.
  std::vector<std::string> parameter_columns() const;  // a vector parameter as <name>_1..<name>_n
  std::string header() const;
  std::string row(const CaseResult& result) const;     // one line, with its '\n'

  // The metrics' values from a run's logs (an Error naming the log or column when one is missing).
  std::vector<double> reduce(const LogBook& logs) const;

 private:
  Sweep() = default;
  class Reader;
  void finish_case(Simulator& simulator, const RunOptions& run, CaseResult& result) const;

  std::string file_, name_;
  const Registry* registry_ = nullptr;
  std::shared_ptr<const Diagram> diagram_;
  std::vector<SweepGridParameter> grid_;
  std::vector<SweepDistribution> random_;
  std::vector<std::uint64_t> random_keys_;  // one stream per random parameter
  std::uint64_t seed_ = 0;                   // random.seed
  std::uint64_t seed_key_ = 0;              // the stream of the cases' run seeds
  long draws_ = 1;
  long points_ = 1;
  std::vector<SweepMetric> metrics_;
  bool keep_logs_ = false;
};

// The cases of shard I of M (`--shard I/M`): those with i mod M = I.
std::vector<long> shard_cases(long cases, long shard, long shards);

// Runs cases on `jobs` threads (the calling thread is one of them): each thread takes the next
// case from `next` (a negative number: no more) and hands what it gave to `done`, which is called
// under a lock, one result at a time. `next` must be safe to call from any thread. With
// `logs_root`, case i's logs go to logs_root/case_<i>/ (the sweep's keep_logs). An exception from
// `next` or `done` stops every thread after its case and is rethrown here. Once `stop` is
// requested no thread takes another case, the running ones get it in their RunOptions::stop, and
// a case whose run it stopped midway is not handed to `done`.
void run_cases(const Sweep& sweep, int jobs, const std::function<long()>& next,
               const std::function<void(CaseResult&&)>& done,
               const std::optional<std::filesystem::path>& logs_root = {}, const StopRequest* stop = nullptr);

// The cases still to run and the results that came back, for any number of threads at once (and,
// under MPI, for the other processes: engine/analysis/mpi/sweep_mpi.cpp serves them from the same queue).
class SweepQueue {
 public:
  // `progress`, if any, is called after each result with (cases done, cases in all, cases failed).
  // `journal`, if any, gets each result's row as it arrives (docs/sweeps.md#nothing-finished-is-lost).
  explicit SweepQueue(std::vector<long> cases, std::function<void(long, long, long)> progress = {},
                      SweepJournal* journal = nullptr);
  // The next case to run, or -1 when none is left.
  long next();
  // Appends the result to the journal, then keeps it in its case's place.
  void done(CaseResult&& result);
  // Every result that came back, in the order of the cases (a case that never came back, the
  // sweep stopped or its process lost, is left out).
  std::vector<CaseResult> results() &&;

 private:
  std::vector<long> cases_;
  std::function<void(long, long, long)> progress_;
  SweepJournal* journal_;
  std::atomic<std::size_t> next_{0};
  std::mutex lock_;
  std::unordered_map<long, std::size_t> position_;  // case number -> index into cases_
  std::vector<CaseResult> results_;
  long finished_ = 0, failed_ = 0;
};

struct SweepOptions {
  int jobs = 0;            // threads; 0: the machine's cores
  long shard = 0, shards = 1;
  std::optional<std::filesystem::path> logs_root;  // keep_logs: case i's logs in logs_root/case_<i>/
  // After each case, under a lock: (cases done, cases in all, cases failed).
  std::function<void(long, long, long)> progress;
  // Asked to stop (SIGINT, SIGTERM): no further case is handed out (see run_cases).
  const StopRequest* stop = nullptr;
  // Each finished case's row is appended here as it ends (docs/sweeps.md#nothing-finished-is-lost).
  SweepJournal* journal = nullptr;
  // The cases to run (of the shard's): unset, all of them; --resume gives those its journal lacks.
  std::optional<std::vector<long>> cases;
};

// Runs the sweep's cases (its shard's, or options.cases) on this machine; the results in case
// order (without the cases a stop request left unfinished).
std::vector<CaseResult> run_sweep(const Sweep& sweep, const SweepOptions& options = {});

// The machine's cores (std::thread::hardware_concurrency, at least 1).
int machine_cores();

}  // namespace blockrun
