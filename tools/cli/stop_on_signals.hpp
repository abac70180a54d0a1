// SIGINT (Ctrl-C) and SIGTERM (a batch system's preemption) as a StopRequest: the run or sweep in
// progress ends cleanly and blockrun exits 128 + the signal's number (130, 143).
#pragma once

#include "engine/run/stop_request.hpp"

namespace blockrun::cli {

// The process's one StopRequest, its handlers installed at the first call. A second signal of the
// same kind takes the system's default action, so a second Ctrl-C ends a run that does not stop.
// A signal that was ignored when the process started (a shell's background job) stays ignored.
StopRequest& stop_on_signals();

// The exit status of a process that stopped on `request`'s signal: 128 + its number.
int exit_status_after(const StopRequest& request);

}  // namespace blockrun::cli
