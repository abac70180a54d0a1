// Sweeps across machines (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram): `mpirun -np P blockrun sweep SWEEP.json --out DIR`. The
// processes share the cases through a dynamic queue held by process 0 (cases take uneven time, so
// each process asks for the next case when one of its threads is free) and send their results to
// process 0, which writes DIR/results.csv: the same bytes as a one-machine run.
//
// Only the blockrun program and this library know MPI (Debian's Open MPI, found by CMake's
// find_package(MPI)); the engine's sweep API is the same with or without it.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "engine/analysis/sweep.hpp"

namespace blockrun::mpi {

// MPI for the life (start one only when launched_by_mpi(), engine/analysis/sweep.hpp: a plain
// `blockrun sweep` never initialises MPI)  of the object: MPI_Init_thread on construction, MPI_Finalize on destruction.
// MPI errors are returned, not fatal: a message to a process that died must not end this one.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // The processes on this machine (Open MPI's OMPI_COMM_WORLD_LOCAL_SIZE; 1 when unknown): the
  // default --jobs shares the machine's cores among them.
  int local_size() const { return local_size_; }
  // MPI_THREAD_FUNNELED was granted: a process may run cases on threads while its main thread,
  // alone, calls MPI.
  bool threads() const { return threads_; }
  // A process of the session died: MPI_Finalize, which waits for every process, may then wait
  // forever, so the destructor leaves it out.
  void lost_a_process() { finalize_ = false; }

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
  bool threads_ = false;
  bool finalize_ = true;
};

// Each process tells process 0 it is alive this often, and process 0 tells each of them; one
// that says nothing for kSilence has stopped (docs/sweeps.md#when-a-process-dies).
inline constexpr std::chrono::milliseconds kHeartbeat{500};
inline constexpr std::chrono::seconds kSilence{5};

// A case given to a process that stopped before sending its result back.
struct MissingCase {
  long index = -1;
  int process = -1;
};

struct MpiSweepResults {
  std::vector<CaseResult> results;   // the cases that ran, in the order of `cases`
  std::vector<MissingCase> missing;  // the cases that did not, in case order
};

// Runs `cases` across every process of the session, `jobs` threads in each (without
// MPI_THREAD_FUNNELED, one). On process 0: every result, in the order of `cases`, with
// CaseResult::worker "<process>.<thread>", and `progress` called after each (done, all, failed);
// on the others nothing.
//
// A process that dies (docs/sweeps.md#when-a-process-dies) does not stop the others when mpirun
// lets them go on (`mpirun --enable-recovery`): process 0 gives up on a process it has not heard
// from for kSilence, lists the cases that process held as missing and runs the rest with the
// others. A process other than 0 that has not heard from process 0 for kSilence says so on
// stderr and exits with status 1 at once.
//
// Process 0 appends each result to `journal` as it arrives (docs/sweeps.md#nothing-finished-is-lost).
// Once `stop` is requested (SIGINT, SIGTERM: mpirun passes them to every process), no process
// takes another case, and a case whose run was stopped midway is not a result.
MpiSweepResults run_sweep(Session& session, const Sweep& sweep, const std::vector<long>& cases, int jobs,
                          const std::optional<std::filesystem::path>& logs_root,
                          const std::function<void(long, long, long)>& progress, SweepJournal* journal = nullptr,
                          const StopRequest* stop = nullptr);

}  // namespace blockrun::mpi
