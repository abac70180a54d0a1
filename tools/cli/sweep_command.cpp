#include "tools/cli/sweep_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>

#include "engine/analysis/sweep.hpp"
#include "engine/run/simulator.hpp"
#include "engine/analysis/sweep_results.hpp"
#include "blocks/pictures/sweep_plot.hpp"
#ifdef BLOCKRUN_HAVE_MPI
#include "engine/analysis/mpi/sweep_mpi.hpp"
#endif

namespace fs = std::filesystem;

namespace blockrun::cli {

namespace {

// A progress bar over cases, with the time left, on stderr when it is a terminal.
std::function<void(long, long, long)> case_progress(bool quiet) {
  if (quiet || !isatty(STDERR_FILENO)) return {};
  const auto started = std::chrono::steady_clock::now();
  return [started, last = std::chrono::steady_clock::time_point{}](long done, long all, long failed) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (done < all && now - last < std::chrono::milliseconds(100)) return;  // ten redraws a second at most
    last = now;
    const double elapsed = std::chrono::duration<double>(now - started).count();
    const double left = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(all - done) : 0;
    const int width = 30;
    const int filled = all > 0 ? static_cast<int>(width * done / all) : width;
    std::fprintf(stderr, "\r[%.*s%*s] case %ld/%ld, %ld failed, %.0f s left ", filled, "##############################",
                 width - filled, "", done, all, failed, left);
    if (done >= all) std::fprintf(stderr, "\r%*s\r", width + 60, "");
    std::fflush(stderr);
  };
}

// "K=400, q0=[...]" for the list of failed cases.
std::string parameters_text(const SweepCase& c) {
  std::string text;
  for (const auto& [name, value] : c.parameters) {
    std::string v = value.dump();
    if (v.size() > 40) v = v.substr(0, 37) + "...";
    text += (text.empty() ? "" : ", ") + name + "=" + v;
  }
  return text;
}

void print_summary(const Sweep& sweep, const std::vector<CaseResult>& results, long failed, double seconds, int jobs,
                   int processes, const fs::path& out, const std::vector<fs::path>& files) {
  const auto precision = std::cout.precision(3);
  std::cout << sweep.name() << ": " << results.size() << " case" << (results.size() == 1 ? "" : "s") << ", " << failed
            << " failed, in " << seconds << " s on " << jobs << " thread" << (jobs == 1 ? "" : "s");
  if (processes > 1) std::cout << " in each of " << processes << " processes";
  std::cout << " (" << (seconds > 0 ? static_cast<double>(results.size()) / seconds : 0.0) << " cases/s)\n";
  std::cout.precision(precision);
  int listed = 0;
  for (const CaseResult& r : results) {
    if (r.ok) continue;
    if (++listed > 10) {
      std::cout << "  ... and " << failed - 10 << " more failed cases: see results.csv\n";
      break;
    }
    std::cout << "  case " << r.index << " (" << parameters_text(sweep.case_at(r.index)) << ") failed: " << r.message << "\n";
  }
  std::cout << "wrote " << files.size() << " files in " << out.string() << "/:";
  for (const fs::path& f : files) std::cout << " " << f.filename().string();
  std::cout << "\n";
}

#ifdef BLOCKRUN_HAVE_MPI
// A word of a command line as a shell reads it back.
std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:@%+-") ==
                           std::string::npos)
    return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// A sweep under MPI that lost a process (docs/sweeps.md#when-a-process-dies): which cases are
// missing and the command that runs them. results.csv is not written: it never lists a case that
// did not run.
void print_missing(const SweepCommand& command, const Sweep& sweep, const mpi::MpiSweepResults& outcome,
                   long failed, double seconds, int processes, const fs::path& out) {
  const long all = static_cast<long>(outcome.results.size() + outcome.missing.size());
  const auto precision = std::cout.precision(3);
  std::cout << sweep.name() << ": " << all << " case" << (all == 1 ? "" : "s") << ", " << outcome.missing.size()
            << " missing, " << failed << " failed, in " << seconds << " s in " << processes << " processes\n";
  std::cout.precision(precision);
  std::map<int, std::vector<long>> by_process;
  for (const mpi::MissingCase& m : outcome.missing) by_process[m.process].push_back(m.index);
  for (const auto& [process, cases] : by_process) {
    std::cout << "  process " << process << " stopped before sending back case" << (cases.size() == 1 ? "" : "s");
    for (std::size_t k = 0; k < cases.size(); ++k) std::cout << (k ? ", " : " ") << cases[k];
    std::cout << "\n";
  }
  std::cout << "results.csv is written when every case has run; the finished ones are kept in " << out.string()
            << "/. To run the missing ones:\n  blockrun sweep " << shell_word(command.sweep_file) << " --out "
            << shell_word(out.string());
  if (command.shards > 1) std::cout << " --shard " << command.shard << "/" << command.shards;
  std::cout << " --resume\n";
}
#endif

}  // namespace

int run_sweep_command(const SweepCommand& command, const Registry& registry, int& argc, char**& argv) {
  int rank = 0, processes = 1, local_processes = 1;
#ifdef BLOCKRUN_HAVE_MPI
  std::unique_ptr<mpi::Session> session;
  if (launched_by_mpi()) {
    session = std::make_unique<mpi::Session>(argc, argv);
    rank = session->rank();
    processes = session->size();
    local_processes = session->local_size();
  }
#else
  (void)argc;
  (void)argv;
  if (launched_by_mpi())
    throw Error("this blockrun was built without MPI, and mpirun started it", {},
                "install libopenmpi-dev and build again (cmake finds MPI by itself), or run one process with --jobs N");
#endif
  try {
    const Sweep sweep = Sweep::load(command.sweep_file, registry);
    const fs::path out = command.out.value_or(default_out_dir(sweep.name()));
    const int jobs = command.jobs > 0 ? command.jobs : std::max(1, machine_cores() / local_processes);
    const std::vector<long> cases = shard_cases(sweep.cases(), command.shard, command.shards);
    std::optional<fs::path> logs_root;
    if (sweep.keep_logs()) logs_root = out;
    const auto progress = rank == 0 ? case_progress(command.quiet) : std::function<void(long, long, long)>{};
    const auto started = std::chrono::steady_clock::now();
    std::vector<CaseResult> results;
#ifdef BLOCKRUN_HAVE_MPI
    if (session && processes > 1) {
      mpi::MpiSweepResults outcome = mpi::run_sweep(*session, sweep, cases, jobs, logs_root, progress);
      if (rank != 0) return kExitOk;
      if (!outcome.missing.empty()) {
        long failed = 0;
        for (const CaseResult& r : outcome.results) failed += r.ok ? 0 : 1;
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        if (progress) std::fputc('\n', stderr);  // the progress bar stopped short of the end
        print_missing(command, sweep, outcome, failed, seconds, processes, out);
        return kExitRunFailed;
      }
      results = std::move(outcome.results);
    }
#endif
    if (processes == 1) {
      SweepOptions options;
      options.jobs = jobs;
      options.shard = command.shard;
      options.shards = command.shards;
      options.logs_root = logs_root;
      options.progress = progress;
      results = run_sweep(sweep, options);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (rank != 0) return kExitOk;
    std::vector<fs::path> files = write_sweep_results(sweep, results, out, command.shard, command.shards);
    if (command.plot) {
      pictures::SweepPlotColumns columns;
      columns.title = sweep.name();
      for (const SweepGridParameter& g : sweep.grid()) columns.grid.push_back(g.name);
      for (const SweepMetric& m : sweep.metrics()) columns.metrics.push_back(m.name);
      columns.random_cases = sweep.random().empty() ? 0 : sweep.draws_per_point();
      const std::vector<fs::path> pictures = pictures::plot_sweep(files[0], columns, out);
      files.insert(files.end(), pictures.begin(), pictures.end());
    }
    long failed = 0;
    for (const CaseResult& r : results) failed += r.ok ? 0 : 1;
    const int threads = static_cast<int>(std::min<long>(jobs, std::max<long>(1, static_cast<long>(cases.size()))));
    if (!command.quiet || failed) print_summary(sweep, results, failed, seconds, threads, processes, out, files);
    return failed ? kExitRunFailed : kExitOk;
  } catch (const Error&) {
    if (rank != 0) return kExitRefused;  // every process refuses the same sweep file: process 0 says why
    throw;
  }
}

int run_merge_command(const std::vector<fs::path>& dirs, const fs::path& out, bool quiet) {
  const MergeSummary summary = merge_sweep_results(dirs, out);
  if (!quiet || summary.failed)
    std::cout << "merged " << dirs.size() << " folders: " << summary.cases << " cases, " << summary.failed
              << " failed, into " << out.string() << "/results.csv\n";
  return summary.failed ? kExitRunFailed : kExitOk;
}

}  // namespace blockrun::cli
