// A request, from outside a run, to end it after the step in progress: Ctrl-C at the command line
// (docs/diagram-format.md#6-running-blockrun), a Stop button in a program that embeds the engine. The run
// then writes every log as a finished run writes it; a sweep hands out no further case.
#pragma once

#include <atomic>

namespace blockrun {

class StopRequest {
 public:
  // Safe in a signal handler and from any thread: one lock-free atomic store. `reason` is not 0
  // (at the command line, the signal's number).
  void request(int reason) noexcept { reason_.store(reason, std::memory_order_relaxed); }
  bool requested() const noexcept { return reason_.load(std::memory_order_relaxed) != 0; }
  // What request() was given, 0 while nothing asked to stop.
  int reason() const noexcept { return reason_.load(std::memory_order_relaxed); }
  void clear() noexcept { reason_.store(0, std::memory_order_relaxed); }

 private:
  static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only touch lock-free atomics");
  std::atomic<int> reason_{0};
};

}  // namespace blockrun
