#pragma once
// One touch or page-key event as every input path produces it: gesture scripts, evemu recordings
// decoded by the evdev decoder, and a live evdev device. Positions are normalized screen
// coordinates, (0, 0) top left, (1, 1) bottom right, after the panel transform.
namespace folio::input {

enum class TouchKind {
  Down,        // a contact starts in `slot` at (x, y)
  Move,        // the contact in `slot` moved to (x, y)
  Up,          // the contact in `slot` lifted (a release: the page keeps the finger's velocity)
  Cancel,      // the contact in `slot` is gone without a release (unplug, revoke, resync):
               // whatever it held falls where gravity takes it, never a flick
  KeyForward,  // a page key: one leaf forward (slot, x, y unused)
  KeyBack,     // a page key: one leaf back
};

struct TouchEvent {
  double t_ms = 0.0;  // milliseconds; scripts and recordings from their start, devices monotonic
  TouchKind kind = TouchKind::Move;
  int slot = 0;       // 0..kTouchSlots-1
  float x = 0.0f;     // [0, 1], left to right
  float y = 0.0f;     // [0, 1], top to bottom
};

constexpr int kTouchSlots = 10;

}  // namespace folio::input
