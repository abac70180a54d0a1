// The run's events (docs/diagram-format.md#events): every located or tested event, in time order,
// kept as the run goes (no text is made per event) and written as DIR/events.csv when it ends,
// header `t,block,event,detail`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/block.hpp"

namespace blockrun {

// One event, as a run's result gives it (Python's r.events).
struct Event {
  double t = 0;
  std::string block;   // the block's path
  std::string event;   // time, crossing, reset or trigger
  std::string detail;  // "u2 - threshold rising"
};

class EventLog final : public EventSink {
 public:
  struct Record {
    double t;
    const Block* block;
    EventKind kind;
    const char* what;     // kept by the block or the simulator for the run
    Crossing direction;   // the crossing's own direction (Either: none to say)
  };

  // Before a run: forgets the last run's events; room for the first ones, so that a run with a
  // few events allocates nothing for them.
  void clear() {
    records_.clear();
    records_.reserve(1024);
  }
  void report(const Block& block, const Step& step, EventKind kind, const char* what, Crossing direction) override {
    records_.push_back({step.t, &block, kind, what, direction});
  }
  bool empty() const { return records_.empty(); }
  const std::vector<Record>& records() const { return records_; }

  static std::string detail(const Record& r);
  std::vector<Event> events() const;
  // Writes DIR/events.csv (17 significant digits for t); throws a write_failure.
  std::filesystem::path write(const std::filesystem::path& dir) const;

 private:
  std::vector<Record> records_;
};

}  // namespace blockrun
