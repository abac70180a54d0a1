// `blockrun sweep` and `blockrun merge` (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram, docs/sweeps.md): thin layers over the engine's
// sweep API (engine/analysis/sweep.hpp) and, under mpirun, engine/analysis/mpi/sweep_mpi.hpp.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/registry.hpp"

namespace blockrun::cli {

struct SweepCommand {
  std::string sweep_file;
  std::optional<std::filesystem::path> out;  // default: out/<sweep name>
  int jobs = 0;                              // 0: the cores (shared among the MPI processes of a machine)
  long shard = 0, shards = 1;
  bool resume = false;  // run only the cases DIR/journal.csv lacks (docs/sweeps.md#nothing-finished-is-lost)
  bool plot = false;
  bool quiet = false;
};

// Runs the sweep; exit status 0 (every case ran), 1 (some failed) or 2 (refused, thrown as Error);
// stopped by SIGINT or SIGTERM, 130 or 143 with the finished cases kept in DIR/journal.csv.
int run_sweep_command(const SweepCommand& command, const Registry& registry, int& argc, char**& argv);

// Joins shard folders into one; exit status 0, or 1 when some case failed (refusals are thrown).
int run_merge_command(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out, bool quiet);

}  // namespace blockrun::cli
