#pragma once
// Touch input from evdev, as folio's main uses it: an evemu recording replayed through the
// device's own decoder, or the live devices under /dev/input. Both are input::TouchSource.
// (The decoder, the evemu reader and the device layer behind it: see the other headers here.)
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

// Decodes a whole evemu recording (evemu-record output, evemu 1.3) into touch events, t_ms from
// its first event. Throws folio::InputError naming file:line on a malformed or truncated file.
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
  // when devices come and go, so ask again after every pump().
  virtual int pollFds(int* fds, int max) const = 0;
  // Reads everything readable now (non-blocking), decodes it into the queue read() drains, and
  // handles hot-plug and ENODEV. Timestamps are CLOCK_MONOTONIC milliseconds.
  virtual void pump() = 0;
  bool finished() const override { return false; }
  double lastEventMs() const override { return -1.0; }
};

}  // namespace folio::platform
