#pragma once
// How folio's main runs the frame loop (src/reader/frame_loop.h) on Linux.
//  - Live (a device, or headless with no input): one poll() on the input fds (devices and the
//    inotify watch, from DeviceTouchSource), one timerfd and a signalfd. At rest it blocks with no
//    timeout: no wakeups, no draws, no vblank requests. While something moves it runs a frame per
//    present (a KMS present waits for the page flip, so frames follow vblank; the DRM fd is not
//    polled because present() consumes its flip event itself); a frame that draws nothing waits
//    for the next frame time on the timerfd; input is read immediately before each frame, so no
//    frame is queued between a touch and its picture, and a slow frame is dropped, not queued.
//  - Virtual time (replays): one simulated frame per 1/60 s of the recording's clock, none
//    dropped, so results never depend on the machine's load.
// Signals: SIGTERM and SIGINT end either loop cleanly (the display is restored by its
// destructor); SIGUSR1 asks for a full e-ink refresh. blockSignals() must run first in main,
// before any thread exists, so that every thread leaves them to the signalfd.
#include <functional>

#include "input/touch_source.h"
#include "reader/frame_loop.h"

namespace folio::platform {

class DeviceTouchSource;

// Blocks SIGTERM, SIGINT and SIGUSR1 in this thread (and in every thread started after it).
void blockSignals();

// Called after every frame (both loops): the frame's time and result. Return false to stop.
using FrameHook = std::function<bool(double now_ms, const reader::FrameResult& result)>;
// Called when a live loop comes to rest (after prefetching), once per rest.
using RestHook = std::function<void()>;

struct LoopEnd {
  bool stopped_by_signal = false;
  bool display_failed = false;
  long frames = 0;
};

// The live loop. device: the touch devices (nullptr: no input, e.g. headless without a
// recording). dt_ms: the frame time. Runs until SIGTERM/SIGINT, the hook says stop, or the
// display fails.
LoopEnd runLive(reader::FrameLoop& loop, DeviceTouchSource* device, double dt_ms,
                const FrameHook& after_frame, const RestHook& at_rest);

// The replay loop in virtual time: frames at f * dt_ms until the source is finished, its last
// event is past and the loop is no longer busy, or max_frames. SIGTERM/SIGINT stop it too.
LoopEnd runReplay(reader::FrameLoop& loop, input::TouchSource& source, double dt_ms,
                  long max_frames, const FrameHook& after_frame);

}  // namespace folio::platform
