#include "engine/run/event_log.hpp"

#include <cerrno>
#include <cstdio>

#include "engine/io/csv.hpp"

namespace blockrun {

std::string EventLog::detail(const Record& r) {
  std::string text = r.what ? r.what : "";
  if (r.direction != Crossing::Either) text += std::string(text.empty() ? "" : " ") + crossing_name(r.direction);
  return text;
}

std::vector<Event> EventLog::events() const {
  std::vector<Event> out;
  out.reserve(records_.size());
  for (const Record& r : records_) out.push_back({r.t, r.block->path(), event_kind_name(r.kind), detail(r)});
  return out;
}

std::filesystem::path EventLog::write(const std::filesystem::path& dir) const {
  const std::filesystem::path path = dir / "events.csv";
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw write_failure(path.string(), "the event log", errno);
  std::string text = "t,block,event,detail\n";
  char number[kCsvNumberChars + 1];
  for (const Record& r : records_) {
    std::snprintf(number, sizeof number, "%.17g", r.t);
    text += csv_line({number, r.block->path(), event_kind_name(r.kind), detail(r)});
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int error_number = errno;
  if (std::fclose(file) != 0 || !written) throw write_failure(path.string(), "the event log", written ? errno : error_number);
  return path;
}

}  // namespace blockrun
