#include "engine/analysis/sweep_results.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <map>

#include <fcntl.h>
#include <unistd.h>

#include "engine/analysis/sweep_journal.hpp"
#include "engine/load/json_source.hpp"

namespace fs = std::filesystem;

namespace blockrun {

namespace {

const std::vector<std::string> kTimingsHeader = {"case", "seconds", "worker"};

std::string seconds_text(double s) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, s, std::chars_format::general, 6).ptr);
}

// Written whole or not at all: the text goes to <file>.tmp in the same folder, is fsync'd, and is
// renamed over the file, so a reader (or a sweep killed meanwhile) finds the old file or the new
// one, never a part (docs/sweeps.md#nothing-finished-is-lost).
void write_file(const fs::path& file, const std::string& text) {
  const fs::path temporary = fs::path(file).concat(".tmp");
  const auto fail = [&](const fs::path& what) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw run_error("cannot write '" + what.string() + "': " + reason, Where::in_file(what.string()));
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) fail(temporary);
  for (std::size_t at = 0; at < text.size();) {
    const ssize_t n = ::write(fd, text.data() + at, text.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      errno = saved;
      fail(temporary);
    }
    at += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) fail(temporary);
  if (std::rename(temporary.c_str(), file.c_str()) != 0) fail(file);
}

// A shard's CSV file, its records not read yet.
CsvReader shard_file(const fs::path& file) {
  std::optional<CsvReader> reader = CsvReader::open(file, Where::in_file(file.string()));
  if (!reader)
    throw Error("cannot read '" + file.string() + "'", Where::in_file(file.string()),
                "each folder to merge is the --out of a `blockrun sweep` run (with --shard I/M)");
  return std::move(*reader);
}

using Fields = std::vector<std::string>;

// A shard folder: what shard.json says and the rows of results.csv and timings.csv by case.
struct Shard {
  fs::path dir;
  long cases = 0;
  std::string sweep;  // the sweep file, as shard.json names it
  Fields header, timings_header;
  std::map<long, Fields> rows, timings;
};

long case_number(const CsvRecord& row, const CsvReader& file) {
  long i = -1;
  const std::string& first = row.fields[0].text;
  const auto [end, ec] = std::from_chars(first.data(), first.data() + first.size(), i);
  if (ec != std::errc() || end != first.data() + first.size() || i < 0)
    throw Error("the row does not start with a case number", file.where(row.line, 1));
  return i;
}

Shard read_shard(const fs::path& dir) {
  Shard s;
  s.dir = dir;
  const fs::path info_file = dir / "shard.json";
  if (!fs::exists(info_file))
    throw Error("'" + dir.string() + "' has no shard.json", Where::in_file(dir.string()),
                "each folder to merge is the --out of a `blockrun sweep ... --shard I/M` run");
  const auto shard_document = parse_json_file(info_file.string());
  const Json info = shard_document->json();
  if (!info.is_object() || !info.contains("cases") || !info["cases"].is_number_integer())
    throw Error("shard.json does not say how many cases the sweep has", shard_document->where(""));
  s.cases = info["cases"].get<long>();
  if (info.contains("sweep") && info["sweep"].is_string()) s.sweep = info["sweep"].get<std::string>();
  const fs::path results = dir / "results.csv";
  CsvReader table = shard_file(results);
  CsvRecord record;
  if (!table.next(record)) throw Error("results.csv is empty", Where::in_file(results.string(), 1));
  s.header = record.texts();
  while (table.next(record)) {
    const long i = case_number(record, table);
    if (!s.rows.emplace(i, record.texts()).second)
      throw Error("case " + std::to_string(i) + " is listed twice", table.where(record.line));
  }
  const fs::path timings = dir / "timings.csv";
  if (fs::exists(timings)) {
    CsvReader t = shard_file(timings);
    if (t.next(record)) s.timings_header = record.texts();
    while (t.next(record)) s.timings.emplace(case_number(record, t), record.texts());
  }
  return s;
}

// A folder's three files: results.csv, timings.csv, and shard.json saying which cases of how many
// it holds.
Json shard_info(const std::string& sweep_file, long cases, long shard, long shards) {
  Json info = Json::object();
  info["blockrun_sweep_shard"] = 1;
  info["sweep"] = sweep_file;
  info["cases"] = cases;
  info["shard"] = shard;
  info["shards"] = shards;
  return info;
}

// With the hashes --resume checks (docs/sweeps.md#nothing-finished-is-lost).
Json sweep_shard_info(const Sweep& sweep, long shard, long shards) {
  Json info = shard_info(sweep.file(), sweep.cases(), shard, shards);
  Json sources = Json::object();
  for (const auto& [file, hash] : sweep_sources(sweep)) sources[file] = hash;
  info["sources"] = std::move(sources);
  return info;
}

std::vector<fs::path> write_folder(const fs::path& dir, const std::string& table, const std::string& timings, const Json& info) {
  fs::create_directories(dir);
  const std::vector<fs::path> files = {dir / "results.csv", dir / "timings.csv", dir / "shard.json"};
  write_file(files[0], table);
  write_file(files[1], timings);
  write_file(files[2], info.dump(2) + "\n");
  return files;
}

std::string ranges_text(const std::vector<long>& cases) {
  std::string text;
  const std::size_t shown = std::min<std::size_t>(cases.size(), 10);
  for (std::size_t k = 0; k < shown; ++k) text += (k ? ", " : "") + std::to_string(cases[k]);
  if (cases.size() > shown) text += " and " + std::to_string(cases.size() - shown) + " more";
  return text;
}

}  // namespace

std::vector<fs::path> write_sweep_results(const Sweep& sweep, const std::vector<CaseResult>& results,
                                          const fs::path& dir, long shard, long shards) {
  std::string table = sweep.header();
  std::string timings = csv_line(kTimingsHeader);
  for (const CaseResult& r : results) {
    table += r.row.empty() ? sweep.row(r) : r.row;  // the journal made it as the case ended
    timings += csv_line({std::to_string(r.index), seconds_text(r.seconds), r.worker});
  }
  return write_folder(dir, table, timings, sweep_shard_info(sweep, shard, shards));
}

fs::path write_sweep_shard_info(const Sweep& sweep, const fs::path& dir, long shard, long shards) {
  fs::create_directories(dir);
  const fs::path file = dir / "shard.json";
  write_file(file, sweep_shard_info(sweep, shard, shards).dump(2) + "\n");
  return file;
}

MergeSummary merge_sweep_results(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw Error("nothing to merge", {}, "blockrun merge DIR... --out DIR");
  std::vector<Shard> shards;
  for (const fs::path& d : dirs) shards.push_back(read_shard(d));
  const Shard& first = shards[0];
  std::map<long, const Shard*> owner;
  std::string table = csv_line(first.header);
  std::string timings = csv_line(first.timings_header.empty() ? kTimingsHeader : first.timings_header);
  for (const Shard& s : shards) {
    if (s.header != first.header || s.cases != first.cases)
      throw Error("'" + s.dir.string() + "' is not a shard of the sweep in '" + first.dir.string() + "'",
                  Where::in_file((s.dir / "results.csv").string(), 1),
                  s.cases != first.cases ? "they have " + std::to_string(s.cases) + " and " + std::to_string(first.cases) + " cases"
                                         : "their results.csv headers differ");
    for (const auto& [i, row] : s.rows) {
      if (i >= s.cases)
        throw Error("case " + std::to_string(i) + " is beyond the sweep's " + std::to_string(s.cases) + " cases",
                    Where::in_file((s.dir / "results.csv").string()));
      if (const auto [it, fresh] = owner.emplace(i, &s); !fresh)
        throw Error("case " + std::to_string(i) + " is in both '" + it->second->dir.string() + "' and '" + s.dir.string() + "'",
                    Where::in_file((s.dir / "results.csv").string()), "merge each shard once");
    }
  }
  std::vector<long> missing;
  for (long i = 0; i < first.cases; ++i)
    if (!owner.count(i)) missing.push_back(i);
  if (!missing.empty())
    throw Error(std::to_string(missing.size()) + " of the sweep's " + std::to_string(first.cases) +
                    " cases are in none of the folders: " + ranges_text(missing),
                {}, "merge every shard: blockrun merge DIR_0 DIR_1 ... --out DIR");
  MergeSummary summary;
  summary.cases = first.cases;
  for (const auto& [i, shard] : owner) {
    const Fields& fields = shard->rows.at(i);
    table += csv_line(fields);  // the shard wrote it with csv_line too: the same bytes
    if (fields.size() >= 2 && fields[fields.size() - 2] != "ok") ++summary.failed;
    if (const auto t = shard->timings.find(i); t != shard->timings.end()) timings += csv_line(t->second);
  }
  summary.files = write_folder(out, table, timings, shard_info(first.sweep, first.cases, 0, 1));
  return summary;
}

}  // namespace blockrun
