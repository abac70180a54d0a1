#include "tools/cli/stop_on_signals.hpp"

#include <csignal>

namespace blockrun::cli {

namespace {

StopRequest request;

extern "C" void on_stop_signal(int signal) { request.request(signal); }

}  // namespace

StopRequest& stop_on_signals() {
  static const bool installed = [] {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND | SA_RESTART;  // the second signal: the default action
    // A signal the process was started with ignored stays ignored: a shell starts a script's
    // background jobs (`blockrun d.json &`) with SIGINT ignored, so that Ctrl-C reaches only the
    // foreground job.
    for (int signal : {SIGINT, SIGTERM}) {
      struct sigaction before {};
      sigaction(signal, nullptr, &before);
      if (before.sa_handler != SIG_IGN) sigaction(signal, &action, nullptr);
    }
    return true;
  }();
  (void)installed;
  return request;
}

int exit_status_after(const StopRequest& stop) { return 128 + stop.reason(); }

}  // namespace blockrun::cli
