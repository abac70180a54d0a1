#include "engine/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <numeric>

namespace blockrun {

int exit_status(const Error& e) { return e.kind() == Error::Kind::RunFailed ? kExitRunFailed : kExitRefused; }

std::string Where::str() const {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) {
      out += ':';
      out += std::to_string(line);
      if (column > 0) {
        out += ':';
        out += std::to_string(column);
      }
    }
    out += ": ";
  }
  if (!block.empty()) {
    out += "block '" + block + "'";
    if (!type.empty()) out += " (" + type + ")";
    out += ": ";
  }
  if (!field.empty()) out += field + ": ";
  if (!port.empty()) out += "port '" + port + "': ";
  if (!parameter.empty()) out += "parameter '" + parameter + "': ";
  return out;
}

Error::Error(std::string message, Where where, std::string hint, Kind kind)
    : std::runtime_error(compose(message, where, hint)),
      message_(std::move(message)),
      where_(std::move(where)),
      hint_(std::move(hint)),
      kind_(kind) {}

std::string Error::compose(const std::string& message, const Where& where, const std::string& hint) {
  std::string out = where.str() + message;
  if (!hint.empty()) out += " (" + hint + ")";
  return out;
}

Error Error::with_block(std::string block, std::string type) const {
  Where w = where_;
  if (w.block.empty()) {
    w.block = std::move(block);
    w.type = std::move(type);
  }
  return Error(message_, w, hint_, kind_);
}

Error Error::with_where(const Where& outer) const {
  Where w = where_;
  if (w.file.empty()) {
    w.file = outer.file;
    w.line = outer.line;
    w.column = outer.column;
  }
  if (w.block.empty()) w.block = outer.block, w.type = outer.type;
  if (w.port.empty()) w.port = outer.port;
  if (w.parameter.empty()) w.parameter = outer.parameter;
  if (w.field.empty()) w.field = outer.field;
  return Error(message_, w, hint_, kind_);
}

// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of two
// neighbouring letters ("Gian" -> "Gain") each count 1; case is ignored.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  };
  std::vector<std::size_t> before(b.size() + 1), previous(b.size() + 1), row(b.size() + 1);
  std::iota(previous.begin(), previous.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      row[j] = std::min({previous[j] + 1, row[j - 1] + 1, previous[j - 1] + (same(a[i - 1], b[j - 1]) ? 0 : 1)});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1]))
        row[j] = std::min(row[j], before[j - 2] + 1);
    }
    std::swap(before, previous);
    std::swap(previous, row);
  }
  return previous[b.size()];
}

namespace {
// Names longer than this get no "did you mean": the distance costs |word| x |candidate|.
constexpr std::size_t kMaxSuggestedLength = 64;

// How many letters are in one word and not in the other (as multisets, case ignored).
std::size_t letters_apart(std::string_view a, std::string_view b) {
  int count[256] = {};
  for (char c : a) ++count[std::tolower(static_cast<unsigned char>(c))];
  for (char c : b) --count[std::tolower(static_cast<unsigned char>(c))];
  std::size_t apart = 0;
  for (int n : count) apart += static_cast<std::size_t>(n < 0 ? -n : n);
  return apart;
}
}  // namespace

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
  // The distance costs |word| x |candidate|: a name longer than any typo worth suggesting gets no
  // suggestion, so a hostile name of n letters costs n, not n^2 per candidate.
  if (word.size() > kMaxSuggestedLength) return {};
  std::string best;
  std::size_t best_distance = std::string::npos;
  std::size_t best_apart = std::string::npos;
  for (const auto& candidate : candidates) {
    if (candidate.size() > kMaxSuggestedLength) continue;
    // The lengths' difference is a lower bound of the distance: skip what cannot be as near.
    const std::size_t gap = word.size() > candidate.size() ? word.size() - candidate.size() : candidate.size() - word.size();
    if (gap > best_distance) continue;
    const std::size_t d = edit_distance(word, candidate);
    if (d > best_distance) continue;
    const std::size_t apart = letters_apart(word, candidate);
    if (d < best_distance || apart < best_apart) {
      best_distance = d;
      best_apart = apart;
      best = candidate;
    }
  }
  // A typo: at most a third of the longer word wrong (and at least one letter allowed).
  const std::size_t allowed = std::max<std::size_t>(1, std::max(word.size(), best.size()) / 3);
  if (best.empty() || best_distance > allowed) return {};
  // A one-letter word is a typo of another only by a missing or extra letter ("q" for "q0"),
  // not by a different letter ("q" for "K").
  if (best_distance > 0 && std::min(word.size(), best.size()) <= 1 && word.size() == best.size()) return {};
  return best;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string near = nearest(word, candidates);
  if (!near.empty()) return "did you mean '" + near + "'?";
  if (candidates.empty()) return {};
  if (candidates.size() > 12) {
    std::vector<std::string> first(candidates.begin(), candidates.begin() + 12);
    return "expected one of: " + join(first) + ", ...";
  }
  return "expected one of: " + join(candidates);
}

Error write_failure(const std::string& file, const std::string& what, int error_number) {
  const std::string reason = error_number != 0 ? std::strerror(error_number) : "the write failed";
  return run_error("cannot write " + what + ": " + reason, Where::in_file(file));
}

std::string exception_text(const std::exception& e) {
  if (dynamic_cast<const Error*>(&e)) return e.what();
  if (dynamic_cast<const std::bad_alloc*>(&e)) return "out of memory";
  if (dynamic_cast<const std::length_error*>(&e)) return "a size beyond what memory can hold";
  if (const auto* f = dynamic_cast<const std::filesystem::filesystem_error*>(&e)) {
    // Its what() is "filesystem error: <what was done>: <why> [path]": rebuilt from its parts.
    std::string what = f->what();
    const std::string prefix = "filesystem error: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    const std::string why = ": " + f->code().message();
    if (const auto at = what.find(why); at != std::string::npos) what = what.substr(0, at);
    std::string out = what;
    if (!f->path1().empty()) out += " '" + f->path1().string() + "'";
    if (!f->path2().empty()) out += " and '" + f->path2().string() + "'";
    return out + ": " + f->code().message();
  }
  // Anything else: its message, without the standard library's names.
  std::string what = e.what();
  for (std::size_t at; (at = what.find("std::")) != std::string::npos;) what.erase(at, 5);
  return what.empty() ? "an unexpected failure" : what;
}

std::string bytes_text(double bytes) {
  char text[64];
  if (bytes >= 1024.0 * 1024 * 1024)
    std::snprintf(text, sizeof text, "%.0f bytes (%.1f GiB)", bytes, bytes / (1024.0 * 1024 * 1024));
  else if (bytes >= 1024.0 * 1024)
    std::snprintf(text, sizeof text, "%.0f bytes (%.1f MiB)", bytes, bytes / (1024.0 * 1024));
  else
    std::snprintf(text, sizeof text, "%.0f bytes", bytes);
  return text;
}

std::string number_text(double x) {
  // Shortest either way; between 1e-4 and 1e15 written out (200000, not 2e+05), as people write
  // times, elsewhere with an exponent (1e+20, 1e-06).
  char buffer[400];
  const double magnitude = std::abs(x);
  const bool fixed = magnitude == 0 || (magnitude >= 1e-4 && magnitude < 1e15);
  const auto result = fixed ? std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed)
                            : std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return std::string(text.substr(first, last - first + 1));
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += items[i];
  }
  return out;
}

}  // namespace blockrun
