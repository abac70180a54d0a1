#include "tools/cli/sweep_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "engine/analysis/sweep.hpp"
#include "engine/analysis/sweep_journal.hpp"
#include "engine/run/simulator.hpp"
#include "engine/analysis/sweep_results.hpp"
#include "blocks/pictures/sweep_plot.hpp"
#include "tools/cli/stop_on_signals.hpp"
#include "tools/cli/terminal_text.hpp"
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

// `resumed`: how many of the results the journal held (--resume), the others ran in `seconds`.
void print_summary(const Sweep& sweep, const std::vector<CaseResult>& results, long resumed, long failed, double seconds,
                   int jobs, int processes, const fs::path& out, const std::vector<fs::path>& files) {
  const auto precision = std::cout.precision(3);
  const long ran = static_cast<long>(results.size()) - resumed;
  std::cout << sweep.name() << ": " << results.size() << " case" << (results.size() == 1 ? "" : "s") << ", " << failed
            << " failed";
  if (resumed > 0) std::cout << " (" << resumed << " from the journal, " << ran << " run now)";
  std::cout << ", in " << seconds << " s on " << jobs << " thread" << (jobs == 1 ? "" : "s");
  if (processes > 1) std::cout << " in each of " << processes << " processes";
  std::cout << " (" << (seconds > 0 ? static_cast<double>(ran) / seconds : 0.0) << " cases/s)\n";
  std::cout.precision(precision);
  int listed = 0;
  for (const CaseResult& r : results) {
    if (r.ok) continue;
    if (++listed > 10) {
      std::cout << "  ... and " << failed - 10 << " more failed cases: see results.csv\n";
      break;
    }
    std::cout << "  case " << r.index << " (" << parameters_text(sweep.case_at(r.index)) << ") failed: " << terminal_text(r.message) << "\n";
  }
  std::cout << "wrote " << files.size() << " files in " << out.string() << "/:";
  for (const fs::path& f : files) std::cout << " " << f.filename().string();
  std::cout << "\n";
}

// `s` as the shell reads it back: bare when it is plain, else in single quotes.
std::string shell_word(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_-./=:+,@%").find(c) != std::string_view::npos;
  });
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The command that continues a stopped sweep: the same one with --resume.
std::string resume_command(const SweepCommand& command, const fs::path& out) {
  std::string text = "blockrun sweep " + shell_word(command.sweep_file) + " --out " + shell_word(out.string()) + " --resume";
  if (command.jobs > 0) text += " --jobs " + std::to_string(command.jobs);
  if (command.shards > 1) text += " --shard " + std::to_string(command.shard) + "/" + std::to_string(command.shards);
  if (command.plot) text += " --plot";
  if (command.quiet) text += " --quiet";
  return text;
}

#ifdef BLOCKRUN_HAVE_MPI
// A sweep under MPI that lost a process (docs/sweeps.md#when-a-process-dies): which cases are
// missing and the command that runs them. results.csv is not written: it never lists a case that
// did not run; the journal keeps the finished ones.
void print_missing(const SweepCommand& command, const Sweep& sweep, const mpi::MpiSweepResults& outcome, long finished,
                   long failed, double seconds, int processes, const fs::path& out) {
  const long all = finished + static_cast<long>(outcome.missing.size());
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
            << "/journal.csv. To run the missing ones:\n  " << resume_command(command, out) << "\n";
}
#endif

// A fresh sweep into a folder that holds another's journal starts over, and says so.
void say_if_starting_over(const fs::path& out) {
  const fs::path journal = out / "journal.csv";
  std::error_code ec;
  if (!fs::is_regular_file(journal, ec) || fs::file_size(journal, ec) == 0) return;
  std::cerr << "blockrun: starting the sweep over in " << out.string() << "/: the cases its journal.csv kept are run again"
            << " (--resume continues a stopped sweep instead)\n";
}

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
  const StopRequest& stop = stop_on_signals();
  try {
    const Sweep sweep = Sweep::load(command.sweep_file, registry);
    const fs::path out = command.out.value_or(default_out_dir(sweep.name()));
    const int jobs = command.jobs > 0 ? command.jobs : std::max(1, machine_cores() / local_processes);
    const std::vector<long> cases = shard_cases(sweep.cases(), command.shard, command.shards);
    // The journal (docs/sweeps.md#nothing-finished-is-lost): process 0 keeps it. Every process
    // checks a resume, so that all refuse alike.
    if (command.resume) check_resume(sweep, out, command.shard, command.shards);
    std::optional<SweepJournal> journal;
    std::vector<CaseResult> results;  // the journal's, then this run's
    std::vector<long> to_run = cases;
    if (rank == 0 && command.resume) {
      journal.emplace(SweepJournal::resume(sweep, out));
      results = journal->finished();
      std::set<long> finished;
      for (const CaseResult& r : results) finished.insert(r.index);
      to_run.erase(std::remove_if(to_run.begin(), to_run.end(), [&](long i) { return finished.count(i) > 0; }), to_run.end());
      if (!command.quiet)
        std::cerr << "blockrun: resuming " << sweep.name() << ": " << results.size() << " of " << cases.size()
                  << " cases finished before, " << to_run.size() << " to run\n";
    } else if (rank == 0) {
      say_if_starting_over(out);
      write_sweep_shard_info(sweep, out, command.shard, command.shards);
      journal.emplace(SweepJournal::start(sweep, out));
    }
    const long resumed = static_cast<long>(results.size());
    std::optional<fs::path> logs_root;
    if (sweep.keep_logs()) logs_root = out;
    const auto progress = rank == 0 ? case_progress(command.quiet) : std::function<void(long, long, long)>{};
    const auto started = std::chrono::steady_clock::now();
    std::vector<CaseResult> ran;
#ifdef BLOCKRUN_HAVE_MPI
    if (session && processes > 1) {
      mpi::MpiSweepResults outcome =
          mpi::run_sweep(*session, sweep, to_run, jobs, logs_root, progress, journal ? &*journal : nullptr, &stop);
      if (rank != 0) return kExitOk;
      if (!outcome.missing.empty()) {
        long failed = 0;
        for (const CaseResult& r : results) failed += r.ok ? 0 : 1;
        for (const CaseResult& r : outcome.results) failed += r.ok ? 0 : 1;
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        if (progress) std::fputc('\n', stderr);  // the progress bar stopped short of the end
        print_missing(command, sweep, outcome, static_cast<long>(results.size() + outcome.results.size()), failed,
                      seconds, processes, out);
        return kExitRunFailed;
      }
      ran = std::move(outcome.results);
    }
#endif
    if (processes == 1) {
      SweepOptions options;
      options.jobs = jobs;
      options.shard = command.shard;
      options.shards = command.shards;
      options.logs_root = logs_root;
      options.progress = progress;
      options.stop = &stop;
      options.journal = journal ? &*journal : nullptr;
      options.cases = to_run;
      ran = run_sweep(sweep, options);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (rank != 0) return kExitOk;
    if (results.empty()) {
      results = std::move(ran);
    } else {
      results.reserve(results.size() + ran.size());
      for (CaseResult& r : ran) results.push_back(std::move(r));
    }
    std::sort(results.begin(), results.end(), [](const CaseResult& a, const CaseResult& b) { return a.index < b.index; });
    if (results.size() < cases.size() && stop.requested()) {
      if (progress) std::cerr << "\n";
      std::cerr << "blockrun: stopped: " << results.size() << " of " << cases.size() << " cases finished, kept in "
                << journal->file().string() << "\nto resume: " << resume_command(command, out) << "\n";
      return exit_status_after(stop);
    }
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
    if (!command.quiet || failed) print_summary(sweep, results, resumed, failed, seconds, threads, processes, out, files);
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
