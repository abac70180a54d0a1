#include "engine/analysis/sweep_results.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/load/json_source.hpp"

namespace fs = std::filesystem;

namespace blockrun {

namespace {

std::string seconds_text(double s) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, s, std::chars_format::general, 6).ptr);
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw Error("cannot write '" + file.string() + "'", Where::in_file(file.string()), "is the folder writable?");
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw Error("cannot read '" + file.string() + "'", Where::in_file(file.string()),
                "each folder to merge is the --out of a `blockrun sweep` run (with --shard I/M)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

// A shard folder: what shard.json says and the rows of results.csv and timings.csv by case.
struct Shard {
  fs::path dir;
  long cases = 0;
  std::string sweep;  // the sweep file, as shard.json names it
  std::string header, timings_header;
  std::map<long, std::string> rows, timings;
};

long case_number(const std::string& row, const fs::path& file, std::size_t line) {
  long i = -1;
  const auto comma = row.find(',');
  const auto [end, ec] = std::from_chars(row.data(), row.data() + std::min(comma, row.size()), i);
  if (ec != std::errc() || end != row.data() + std::min(comma, row.size()) || i < 0)
    throw Error("the row does not start with a case number", Where::in_file(file.string(), static_cast<int>(line), 1));
  return i;
}

Shard read_shard(const fs::path& dir) {
  Shard s;
  s.dir = dir;
  const fs::path info_file = dir / "shard.json";
  if (!fs::exists(info_file))
    throw Error("'" + dir.string() + "' has no shard.json", Where::in_file(dir.string()),
                "each folder to merge is the --out of a `blockrun sweep ... --shard I/M` run");
  const auto info = parse_json_file(info_file.string());
  if (!info->root.is_object() || !info->root.contains("cases") || !info->root["cases"].is_number_integer())
    throw Error("shard.json does not say how many cases the sweep has", info->where(""));
  s.cases = info->root["cases"].get<long>();
  if (info->root.contains("sweep") && info->root["sweep"].is_string()) s.sweep = info->root["sweep"].get<std::string>();
  const fs::path results = dir / "results.csv";
  const std::vector<std::string> lines = lines_of(read_file(results));
  if (lines.empty()) throw Error("results.csv is empty", Where::in_file(results.string(), 1));
  s.header = lines[0];
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const long i = case_number(lines[k], results, k + 1);
    if (!s.rows.emplace(i, lines[k]).second)
      throw Error("case " + std::to_string(i) + " is listed twice", Where::in_file(results.string(), static_cast<int>(k) + 1));
  }
  const fs::path timings = dir / "timings.csv";
  if (fs::exists(timings)) {
    const std::vector<std::string> t = lines_of(read_file(timings));
    if (!t.empty()) s.timings_header = t[0];
    for (std::size_t k = 1; k < t.size(); ++k) s.timings.emplace(case_number(t[k], timings, k + 1), t[k]);
  }
  return s;
}

// A folder's three files: results.csv, timings.csv, and shard.json saying which cases of how many
// it holds.
std::vector<fs::path> write_folder(const fs::path& dir, const std::string& table, const std::string& timings,
                                   const std::string& sweep_file, long cases, long shard, long shards) {
  fs::create_directories(dir);
  Json info = Json::object();
  info["blockrun_sweep_shard"] = 1;
  info["sweep"] = sweep_file;
  info["cases"] = cases;
  info["shard"] = shard;
  info["shards"] = shards;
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

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') fields.back() += '"', ++k;
      else if (c == '"') quoted = false;
      else fields.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

std::vector<fs::path> write_sweep_results(const Sweep& sweep, const std::vector<CaseResult>& results,
                                          const fs::path& dir, long shard, long shards) {
  std::string table = sweep.header();
  std::string timings = "case,seconds,worker\n";
  for (const CaseResult& r : results) {
    table += sweep.row(r);
    timings += std::to_string(r.index) + "," + seconds_text(r.seconds) + "," + csv_field(r.worker) + "\n";
  }
  return write_folder(dir, table, timings, sweep.file(), sweep.cases(), shard, shards);
}

MergeSummary merge_sweep_results(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw Error("nothing to merge", {}, "blockrun merge DIR... --out DIR");
  std::vector<Shard> shards;
  for (const fs::path& d : dirs) shards.push_back(read_shard(d));
  const Shard& first = shards[0];
  std::map<long, const Shard*> owner;
  std::string table = first.header + "\n";
  std::string timings = (first.timings_header.empty() ? std::string("case,seconds,worker") : first.timings_header) + "\n";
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
    const std::string& row = shard->rows.at(i);
    table += row + "\n";
    const std::vector<std::string> fields = split_csv_line(row);
    if (fields.size() >= 2 && fields[fields.size() - 2] != "ok") ++summary.failed;
    if (const auto t = shard->timings.find(i); t != shard->timings.end()) timings += t->second + "\n";
  }
  summary.files = write_folder(out, table, timings, first.sweep, first.cases, 0, 1);
  return summary;
}

}  // namespace blockrun
