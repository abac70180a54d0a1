// A sweep's files (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram): DIR/results.csv, one row per case in case order and nothing that
// depends on how the work was split, so it is byte-identical across --jobs, shards and processes;
// DIR/timings.csv, who ran each case and how long it took; DIR/shard.json, which cases of how many
// the folder holds, so that `blockrun merge` can tell a missing case from the end of the sweep, and
// the hashes of the sweep's files, so that `--resume` can tell they are unchanged.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/analysis/sweep.hpp"
#include "engine/io/csv.hpp"  // the files' fields: csv_field, split_csv_line

namespace blockrun {

// Writes results.csv, timings.csv and shard.json into dir (made if missing), each whole or not
// at all (a temporary file in dir renamed over it). `results` are the shard's, in case order.
// Returns the files written.
std::vector<std::filesystem::path> write_sweep_results(const Sweep& sweep, const std::vector<CaseResult>& results,
                                                       const std::filesystem::path& dir, long shard = 0, long shards = 1);

// Writes dir/shard.json alone, as a sweep starts: the shard, and the hashes of the sweep's files
// (sweep_journal.hpp's sweep_sources) that --resume checks. Returns the file.
std::filesystem::path write_sweep_shard_info(const Sweep& sweep, const std::filesystem::path& dir, long shard = 0,
                                             long shards = 1);

struct MergeSummary {
  long cases = 0;
  long failed = 0;
  std::vector<std::filesystem::path> files;
};

// Joins the folders of shards (each a `blockrun sweep --shard` --out) into out/results.csv and
// out/timings.csv, in case order: the results.csv a one-machine run writes. Refuses (Error) folders
// of different sweeps (headers or case counts that differ), a case found twice and a case found in
// none, naming the folders and cases.
MergeSummary merge_sweep_results(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

}  // namespace blockrun
