// The SIGTERM/SIGINT stop flag (stop_signal.h).
#include "kms/stop_signal.h"

#include <signal.h>
#include <unistd.h>

namespace folio::platform {
namespace {

volatile sig_atomic_t g_stop = 0;

void onStopSignal(int sig) {
  if (g_stop) {  // asked twice: let the default action end the program
    signal(sig, SIG_DFL);
    kill(getpid(), sig);  // blocked until the handler returns, then the default action
    return;
  }
  g_stop = 1;
}

}  // namespace

void installStopSignalHandlers() {
  struct sigaction sa{};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: blocking waits return EINTR
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

bool stopRequested() { return g_stop != 0; }
void requestStop() { g_stop = 1; }
void clearStopRequest() { g_stop = 0; }

}  // namespace folio::platform
