#pragma once
// Touch input from evdev, as folio's main uses it: an evemu recording replayed through the
// device's own decoder, or the live devices under /dev/input. Both are input::TouchSource.
// Behind them (other headers here): evemu.h (the recording format), touch_decoder.h (what the
// decoder does with protocols A/B, single touch, pens, palms, page keys, SYN_DROPPED),
// evdev_device.h (discovery, hot-plug, ENODEV, clocks) over evdev_sys.h (the system calls, which
// tests replace with a fake kernel), synth.h and touch_script.h (folio-touch).
//
// Events: Down/Move/Up/Cancel with slots 0..9 and positions in [0, 1] after the transform, and
// KeyForward/KeyBack for page keys (on press; autorepeat ignored). Cancel comes from a palm or
// a device that went away (ENODEV), never from a normal lift.
#include <functional>
#include <memory>
#include <string>

#include "input/touch_source.h"

namespace folio::platform {

// The panel transform: first swap the x and y axes (with their ranges), then invert each axis
// within its range. Options --swap-xy, --invert-x, --invert-y (folio and folio-touch).
struct PanelTransform {
  bool swap_xy = false;
  bool invert_x = false;
  bool invert_y = false;
};

// Decodes a whole evemu recording (evemu-record output, evemu 1.3; evemu-describe output gives
// no events) into touch events, t_ms from its first event (E: line), never going backwards.
// Throws folio::InputError naming file:line on a malformed, truncated or garbled file (also one
// that ends inside a frame), "file: ..." when it cannot be read.
std::unique_ptr<input::ReplayTouchSource> openRecording(const std::string& path,
                                                        const PanelTransform& transform);

// The live devices: every /dev/input/event* with touch axes or page keys (devices that appear
// later are added through an inotify watch on /dev/input), or only `touch_path` when given.
// ENODEV cancels every contact, and the device is reopened and resynced when it is back.
class DeviceTouchSource : public input::TouchSource {
 public:
  using Warn = std::function<void(const std::string& line)>;
  // Throws folio::InputError when `touch_path` is given and cannot be opened as a touch device.
  // With no path and no device found it still succeeds (a device may appear later) and warns.
  static std::unique_ptr<DeviceTouchSource> open(const std::string& touch_path,
                                                 const PanelTransform& transform, Warn warn);
  // The file descriptors to poll for POLLIN (input devices and the inotify watch); they change
  // when devices come and go, so ask again after every pump(). At most 1 + number of devices.
  virtual int pollFds(int* fds, int max) const = 0;
  // Reads everything readable now (non-blocking, in batches), decodes it into the queue read()
  // drains, and handles hot-plug, SYN_DROPPED and ENODEV. Cheap when nothing is readable, so
  // calling it right before each frame's read() is fine. Timestamps are CLOCK_MONOTONIC
  // milliseconds, never later than the pump() that read them: read(now_ms) wants now_ms on that
  // clock (clock_gettime(CLOCK_MONOTONIC) in ms), and then returns everything pumped so far.
  virtual void pump() = 0;
  bool finished() const override { return false; }
  double lastEventMs() const override { return -1.0; }
};

}  // namespace folio::platform
