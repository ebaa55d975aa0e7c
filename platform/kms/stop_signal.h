#pragma once
// A stop flag for the main loop, set by SIGTERM and SIGINT: the loop ends, destructors run, and the
// KMS display restores the previous mode (a signal handler itself may not call into DRM or EGL).
// The handlers are installed without SA_RESTART so a blocking wait (page flip, input poll) returns
// with EINTR and the loop sees the flag promptly.

namespace folio::platform {

// Installs the SIGTERM and SIGINT handlers (idempotent). A second signal of the same kind while the
// flag is already set falls back to the default action (kills), so a stuck program can still be ended.
void installStopSignalHandlers();

bool stopRequested();      // async-signal-safe read of the flag
void requestStop();        // sets the flag from ordinary code (e.g. a "quit" gesture)
void clearStopRequest();   // for tests

}  // namespace folio::platform
