// Sweeps across machines (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram): `mpirun -np P blockrun sweep SWEEP.json --out DIR`. The
// processes share the cases through a dynamic queue held by process 0 (cases take uneven time, so
// each process asks for the next case when one of its threads is free) and send their results to
// process 0, which writes DIR/results.csv: the same bytes as a one-machine run.
//
// Only the blockrun program and this library know MPI (Debian's Open MPI, found by CMake's
// find_package(MPI)); the engine's sweep API is the same with or without it.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "engine/analysis/sweep.hpp"

namespace blockrun::mpi {

// MPI for the life (start one only when launched_by_mpi(), engine/analysis/sweep.hpp: a plain
// `blockrun sweep` never initialises MPI)  of the object: MPI_Init_thread on construction, MPI_Finalize on destruction.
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
  // MPI_THREAD_SERIALIZED was granted: threads other than the main one may call MPI, in turn.
  bool threads() const { return threads_; }

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
  bool threads_ = false;
};

// Runs `cases` across every process of the session, `jobs` threads in each (the threads of
// processes other than 0 take turns with MPI; without MPI_THREAD_SERIALIZED they run one at a
// time). On process 0: every result, in the order of `cases`, with CaseResult::worker
// "<process>.<thread>", and `progress` called after each (done, all, failed); on the others an
// empty vector.
std::vector<CaseResult> run_sweep(const Session& session, const Sweep& sweep, const std::vector<long>& cases, int jobs,
                                  const std::optional<std::filesystem::path>& logs_root,
                                  const std::function<void(long, long, long)>& progress);

}  // namespace blockrun::mpi
