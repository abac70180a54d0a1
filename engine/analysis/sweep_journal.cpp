#include "engine/analysis/sweep_journal.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "engine/analysis/sweep_results.hpp"
#include "engine/counter_random.hpp"
#include "engine/io/csv.hpp"
#include "engine/load/json_source.hpp"

namespace fs = std::filesystem;

namespace blockrun {

namespace {

const char* const kJournal = "journal.csv";

std::string hex16(std::uint64_t h) {
  char text[17];
  for (int k = 15; k >= 0; --k, h >>= 4) text[k] = "0123456789abcdef"[h & 15];
  return std::string(text, 16);
}

std::string timing_text(double s) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, s, std::chars_format::general, 6).ptr);
}

// One case a line: a line break or a backslash in a value becomes \n, \r or \\.
void append_escaped(std::string& out, std::string_view text) {
  for (char c : text) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else out += c;
  }
}

bool unescape(std::string_view text, std::string& out) {
  out.clear();
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] != '\\') {
      out += text[k];
      continue;
    }
    if (++k == text.size()) return false;
    if (text[k] == '\\') out += '\\';
    else if (text[k] == 'n') out += '\n';
    else if (text[k] == 'r') out += '\r';
    else return false;
  }
  return true;
}

std::string journal_header(const Sweep& sweep) {
  std::string header = sweep.header();
  header.pop_back();
  return header + ",seconds,worker,check\n";
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string system_reason() { return std::strerror(errno); }

bool parse_double(const std::string& text, double& x) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  return ec == std::errc() && end == text.data() + text.size();
}

// The files the diagram (and its subsystems) reads: its own, and every existing file a block
// parameter, a diagram parameter or a definition names.
void diagram_sources(const Diagram& d, std::set<fs::path>& files) {
  const auto add = [&](const fs::path& p) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) files.insert(fs::weakly_canonical(fs::absolute(p), ec));
  };
  const auto named = [&](const Json& v) {
    if (!v.is_string()) return;
    const std::string& s = v.get_ref<const std::string&>();
    if (s.empty() || s.size() > 4096 || s.find('\0') != std::string::npos) return;
    const fs::path p(s);
    add(p.is_absolute() ? p : fs::path(d.base_dir) / p);
  };
  add(d.file);
  for (const auto& [name, v] : d.parameters.items()) named(v);
  for (const auto& def : d.definitions) {
    add(def->source);
    if (def->value.is_object())
      for (const auto& [key, v] : def->value.items()) named(v);
  }
  for (const DiagramBlock& b : d.blocks) {
    if (b.params->is_object())
      for (const auto& [key, v] : b.params->items()) named(v);
    if (b.subsystem) diagram_sources(*b.subsystem, files);
  }
}

std::string file_hash(const fs::path& file) {
  std::string hash = "fnv1a64:";
  hash += hex16(counter_random::fnv1a(read_text(file)));
  return hash;
}

}  // namespace

std::string journal_line(const Sweep& sweep, const CaseResult& r) {
  std::string row = sweep.row(r);
  row.pop_back();  // its '\n'
  std::string line;
  line.reserve(row.size() + 48);
  append_escaped(line, row);
  line += ',';
  line += timing_text(r.seconds);
  line += ',';
  append_escaped(line, r.worker);
  const std::uint64_t check = counter_random::fnv1a(line);
  line += ',';
  line += hex16(check);
  line += '\n';
  return line;
}

bool read_journal_line(const Sweep& sweep, std::string_view line, CaseResult& r) {
  if (line.empty() || line.back() != '\n') return false;  // torn by a kill mid-write
  line.remove_suffix(1);
  const std::size_t check_at = line.rfind(',');
  if (check_at == std::string_view::npos || line.size() - check_at - 1 != 16) return false;
  if (hex16(counter_random::fnv1a(line.substr(0, check_at))) != line.substr(check_at + 1)) return false;
  const std::size_t worker_at = line.rfind(',', check_at - 1);
  if (worker_at == std::string_view::npos || worker_at == 0) return false;
  const std::size_t seconds_at = line.rfind(',', worker_at - 1);
  if (seconds_at == std::string_view::npos) return false;
  std::string row, worker;
  if (!unescape(line.substr(0, seconds_at), row) || !unescape(line.substr(worker_at + 1, check_at - worker_at - 1), worker))
    return false;
  row += '\n';
  const std::vector<std::string> fields = split_csv_line(row);
  const std::size_t metrics = sweep.metrics().size();
  const std::size_t first_metric = 2 + sweep.parameter_columns().size();
  if (fields.size() != first_metric + metrics + 2) return false;
  CaseResult result;
  const std::string& index = fields[0];
  const auto [end, ec] = std::from_chars(index.data(), index.data() + index.size(), result.index);
  if (ec != std::errc() || end != index.data() + index.size() || result.index < 0 || result.index >= sweep.cases())
    return false;
  if (!parse_double(std::string(line.substr(seconds_at + 1, worker_at - seconds_at - 1)), result.seconds)) return false;
  result.worker = std::move(worker);
  result.ok = fields[fields.size() - 2] == "ok";
  if (result.ok) {
    result.metrics.resize(metrics);
    for (std::size_t m = 0; m < metrics; ++m)
      if (!parse_double(fields[first_metric + m], result.metrics[m])) return false;
  } else {
    result.message = fields.back();
  }
  // The row must be the one this sweep writes for that result, byte for byte (a row of another
  // sweep, or of another blockrun, is not taken).
  if (sweep.row(result) != row) return false;
  r = std::move(result);
  return true;
}

SweepJournal::SweepJournal(const Sweep& sweep, fs::path file) : sweep_(&sweep), file_(std::move(file)) {}

SweepJournal::SweepJournal(SweepJournal&& other) noexcept
    : sweep_(other.sweep_),
      file_(std::move(other.file_)),
      out_(std::exchange(other.out_, nullptr)),
      finished_(std::move(other.finished_)),
      skipped_(other.skipped_) {}

SweepJournal::~SweepJournal() {
  if (out_) std::fclose(out_);
}

void SweepJournal::open(const char* mode) {
  out_ = std::fopen(file_.c_str(), mode);
  if (!out_)
    throw run_error("cannot write the sweep's journal '" + file_.string() + "': " + system_reason(),
                    Where::in_file(file_.string()));
}

SweepJournal SweepJournal::start(const Sweep& sweep, const fs::path& dir) {
  fs::create_directories(dir);
  SweepJournal journal(sweep, dir / kJournal);
  journal.open("wb");
  const std::string header = journal_header(sweep);
  if (std::fwrite(header.data(), 1, header.size(), journal.out_) != header.size() || std::fflush(journal.out_) != 0)
    throw run_error("cannot write the sweep's journal '" + journal.file_.string() + "': " + system_reason(),
                    Where::in_file(journal.file_.string()));
  return journal;
}

SweepJournal SweepJournal::resume(const Sweep& sweep, const fs::path& dir) {
  SweepJournal journal(sweep, dir / kJournal);
  const fs::path& file = journal.file_;
  if (!fs::is_regular_file(file))
    throw Error("nothing to resume: '" + file.string() + "' does not exist", Where::in_file(file.string()),
                "--resume continues a sweep stopped midway in that --out folder; without --resume the sweep starts from case 0");
  const std::string text = read_text(file);
  const std::string header = journal_header(sweep);
  if (text.compare(0, header.size(), header) != 0)
    throw Error("'" + file.string() + "' is not the journal of this sweep: its header differs", Where::in_file(file.string(), 1),
                "run without --resume to start the sweep over");
  std::map<long, CaseResult> cases;
  std::size_t at = header.size();
  std::size_t kept = at;  // the end of the last whole line
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    const std::size_t stop = end == std::string::npos ? text.size() : end + 1;
    CaseResult r;
    if (read_journal_line(sweep, std::string_view(text).substr(at, stop - at), r))
      cases.emplace(r.index, std::move(r));  // a case found twice: the same row, the first kept
    else
      ++journal.skipped_;
    if (end != std::string::npos) kept = stop;
    at = stop;
  }
  if (kept < text.size()) fs::resize_file(file, kept);  // the torn last line, so the next row starts a line
  for (auto& [i, r] : cases) journal.finished_.push_back(std::move(r));
  journal.open("ab");
  return journal;
}

void SweepJournal::append(const CaseResult& r) {
  line_ = journal_line(*sweep_, r);
  if (std::fwrite(line_.data(), 1, line_.size(), out_) != line_.size() || std::fflush(out_) != 0)
    throw run_error("cannot write case " + std::to_string(r.index) + " to the sweep's journal '" + file_.string() +
                        "': " + system_reason(),
                    Where::in_file(file_.string()));
}

std::vector<std::pair<std::string, std::string>> sweep_sources(const Sweep& sweep) {
  std::set<fs::path> files;
  std::error_code ec;
  files.insert(fs::weakly_canonical(fs::absolute(sweep.file()), ec));
  diagram_sources(sweep.diagram(), files);
  std::vector<std::pair<std::string, std::string>> sources;
  for (const fs::path& f : files) sources.emplace_back(f.string(), file_hash(f));
  return sources;
}

void check_resume(const Sweep& sweep, const fs::path& dir, long shard, long shards) {
  const fs::path info_file = dir / "shard.json";
  const std::string hint = "run without --resume to start the sweep over in that folder";
  if (!fs::is_regular_file(info_file))
    throw Error("nothing to resume: '" + info_file.string() + "' does not exist", Where::in_file(info_file.string()),
                "--resume continues a sweep stopped midway in that --out folder; without --resume the sweep starts from case 0");
  const auto info = parse_json_file(info_file.string());
  const Json& root = info->root;
  if (!root.is_object() || !root.contains("sources") || !root["sources"].is_object())
    throw Error("'" + info_file.string() + "' records no hashes of the sweep's files, so blockrun cannot tell whether they changed",
                info->where(""), hint);
  const auto number = [&](const char* key) { return root.contains(key) && root[key].is_number_integer() ? root[key].get<long>() : -1; };
  if (number("shard") != shard || number("shards") != shards)
    throw Error("the folder holds shard " + std::to_string(number("shard")) + "/" + std::to_string(number("shards")) +
                    " of the sweep, not " + std::to_string(shard) + "/" + std::to_string(shards),
                info->where(root.contains("shard") ? "/shard" : ""),
                "resume with --shard " + std::to_string(number("shard")) + "/" + std::to_string(number("shards")) +
                    " (or without --shard for 0/1)");
  if (number("cases") != sweep.cases())
    throw Error("the sweep has " + std::to_string(sweep.cases()) + " cases, and the folder's has " +
                    std::to_string(number("cases")),
                info->where(root.contains("cases") ? "/cases" : ""), hint);
  std::map<std::string, std::string> now;
  for (auto& [file, hash] : sweep_sources(sweep)) now.emplace(file, hash);
  std::vector<std::string> changed;
  for (const auto& [file, hash] : root["sources"].items()) {
    const auto it = now.find(file);
    if (it == now.end()) {
      changed.push_back("'" + file + "' is no longer read");
    } else {
      if (!hash.is_string() || hash.get<std::string>() != it->second) changed.push_back("'" + file + "' changed");
      now.erase(it);
    }
  }
  for (const auto& [file, hash] : now) changed.push_back("'" + file + "' is read now and was not then");
  if (!changed.empty())
    throw Error("cannot resume: the sweep's files changed since its journal was started: " + join(changed, "; "),
                Where::in_file(info_file.string()),
                "the finished cases would not be the ones this sweep runs; " + hint);
}

}  // namespace blockrun
