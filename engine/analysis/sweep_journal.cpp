#include "engine/analysis/sweep_journal.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include "engine/analysis/sweep_results.hpp"
#include "engine/counter_random.hpp"
#include "engine/io/csv.hpp"
#include "engine/load/json_source.hpp"

namespace fs = std::filesystem;

namespace blockrun {

namespace {

const char* const kJournal = "journal.csv";

void append_hex16(std::string& out, std::uint64_t h) {
  char text[16];
  for (int k = 15; k >= 0; --k, h >>= 4) text[k] = "0123456789abcdef"[h & 15];
  out.append(text, 16);
}

std::string hex16(std::uint64_t h) {
  std::string text;
  append_hex16(text, h);
  return text;
}

// One case a line: a line break or a backslash in a value becomes \n, \r or \\.
void append_escaped(std::string& out, std::string_view text) {
  if (text.find_first_of("\\\n\r") == std::string_view::npos) {
    out += text;  // nearly always
    return;
  }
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
    const Json params = d.params_of(b);
    if (params.is_object())
      for (const auto& [key, v] : params.items()) named(v);
    if (b.subsystem) diagram_sources(*b.subsystem, files);
  }
}

std::string file_hash(const fs::path& file) {
  std::string hash = "fnv1a64:";
  hash += hex16(counter_random::fnv1a(read_text(file)));
  return hash;
}

}  // namespace

namespace {

// The journal's line for r, made in `line` (its memory reused from case to case).
void make_journal_line(const std::string& row, const CaseResult& r, std::string& line) {
  line.clear();
  append_escaped(line, std::string_view(row).substr(0, row.size() - 1));  // without its '\n'
  char number[32];
  line += ',';
  line.append(number, std::to_chars(number, number + sizeof number, r.seconds, std::chars_format::general, 6).ptr);
  line += ',';
  append_escaped(line, r.worker);
  const std::uint64_t check = counter_random::fnv1a(line);
  line += ',';
  append_hex16(line, check);
  line += '\n';
}

}  // namespace

std::string journal_line(const Sweep& sweep, const CaseResult& r) {
  std::string line;
  make_journal_line(r.row.empty() ? sweep.row(r) : r.row, r, line);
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
  result.row = std::move(row);
  r = std::move(result);
  return true;
}

SweepJournal::SweepJournal(const Sweep& sweep, fs::path file) : sweep_(&sweep), file_(std::move(file)) {}

SweepJournal::SweepJournal(SweepJournal&& other) noexcept
    : sweep_(other.sweep_),
      file_(std::move(other.file_)),
      fd_(std::exchange(other.fd_, -1)),
      map_(std::exchange(other.map_, nullptr)),
      size_(other.size_),
      capacity_(other.capacity_),
      finished_(std::move(other.finished_)),
      skipped_(other.skipped_) {}

SweepJournal::~SweepJournal() {
  if (map_) ::munmap(map_, capacity_);
  if (fd_ >= 0) {
    (void)::ftruncate(fd_, static_cast<off_t>(size_));  // the zero bytes after the last line go
    ::close(fd_);
  }
}

void SweepJournal::fail(const std::string& doing) const {
  throw run_error("cannot " + doing + " the sweep's journal: " + system_reason(),
                  Where::in_file(file_.string()));
}

void SweepJournal::open(std::size_t length) {
  fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) fail("open");
  if (::ftruncate(fd_, static_cast<off_t>(length)) != 0) fail("write");
  size_ = length;
  reserve(length);
}

void SweepJournal::reserve(std::size_t bytes) {
  if (map_ && bytes <= capacity_) return;
  const std::size_t step = std::size_t{1} << 20;
  const std::size_t capacity = (std::max(bytes + step, 2 * capacity_) + step - 1) / step * step;
  if (const int e = ::posix_fallocate(fd_, 0, static_cast<off_t>(capacity)); e != 0) {
    errno = e;
    fail("write");
  }
  if (map_) ::munmap(map_, capacity_);
  map_ = nullptr;
  void* map = ::mmap(nullptr, capacity, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
  if (map == MAP_FAILED) fail("map");
  map_ = static_cast<char*>(map);
  capacity_ = capacity;
}

void SweepJournal::append_bytes(std::string_view bytes) {
  if (size_ + bytes.size() > capacity_) reserve(size_ + bytes.size());
  std::memcpy(map_ + size_, bytes.data(), bytes.size());
  size_ += bytes.size();
}

SweepJournal SweepJournal::start(const Sweep& sweep, const fs::path& dir) {
  fs::create_directories(dir);
  SweepJournal journal(sweep, dir / kJournal);
  journal.open(0);
  journal.append_bytes(journal_header(sweep));
  return journal;
}

SweepJournal SweepJournal::resume(const Sweep& sweep, const fs::path& dir) {
  SweepJournal journal(sweep, dir / kJournal);
  const fs::path& file = journal.file_;
  if (!fs::is_regular_file(file))
    throw Error("nothing to resume: '" + file.string() + "' does not exist", Where::in_file(file.string()),
                "--resume continues a sweep stopped midway in that --out folder; without --resume the sweep starts from case 0");
  std::string text = read_text(file);
  text.erase(text.find_last_not_of('\0') + 1);  // a killed sweep's unused journal space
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
  // The torn last line and the zero bytes go, so that the next row starts a line.
  for (auto& [i, r] : cases) journal.finished_.push_back(std::move(r));
  journal.open(kept);
  return journal;
}

void SweepJournal::append(CaseResult& r) {
  if (r.row.empty()) r.row = sweep_->row(r);
  make_journal_line(r.row, r, line_);
  append_bytes(line_);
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
  const Json root = info->json();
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
