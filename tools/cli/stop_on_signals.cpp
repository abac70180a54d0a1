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
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return true;
  }();
  (void)installed;
  return request;
}

int exit_status_after(const StopRequest& stop) { return 128 + stop.reason(); }

}  // namespace blockrun::cli
