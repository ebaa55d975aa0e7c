#pragma once
// The evdev decoder: raw events of one device -> input::TouchEvent, the same for an evemu
// recording and a live device (which only adds the fd, the ioctls and the clock around it).
//
// - A frame ends at SYN_REPORT; its touch events are emitted then, Up/Cancel first, then Move,
//   then Down (each group in slot order), then page keys. Times are the SYN_REPORT's, in ms from
//   the origin (setOriginUs), never going backwards (a timestamp before the previous one is
//   clamped to it).
// - Positions are normalized to [0, 1] from the axis ranges (ABS_MT_POSITION_X/Y, or ABS_X/Y
//   for single-touch panels), then the panel transform: first swap x and y (with their
//   ranges), then invert each within its range. A range with max <= min gives 0.5; values
//   outside the range are clamped: never NaN, never outside [0, 1].
// - Protocol B: slots persist between frames; the first frame's slot is the device's current
//   ABS_MT_SLOT value (caps.abs[ABS_MT_SLOT].value); a slot outside 0..max (or beyond 64)
//   is ignored until the next valid ABS_MT_SLOT; tracking id N -> M in one slot is an Up of N
//   then a Down of M; -1 -> -1 and N -> N are dropped.
// - Protocol A: the contacts between SYN_MT_REPORTs are the whole set; a frame without any (an
//   empty frame) or with BTN_TOUCH 0 lifts everything; a contact with ABS_MT_TOUCH_MAJOR 0
//   (Kobo "phoenix") is no contact. Contacts are followed by ABS_MT_TRACKING_ID when the device
//   sends one, else by nearest position from frame to frame (a jump of more than 0.2 of the
//   panel is a lift and a new contact).
// - Single touch: ABS_X/ABS_Y, in contact while BTN_TOUCH (or BTN_LEFT, for absolute pointers
//   such as QEMU's tablets; or ABS_PRESSURE > 0 when the device has neither) is down. Positions
//   never come from ABS_X/ABS_Y on a device with MT axes.
// - Pens hover without a Down: BTN_TOOL_PEN without BTN_TOUCH; MT_TOOL_PEN with ABS_MT_PRESSURE
//   0 (or without BTN_TOUCH when it has no pressure axis); any contact with ABS_MT_DISTANCE > 0.
//   Palms (ABS_MT_TOOL_TYPE == MT_TOOL_PALM) never give a Down; a contact that becomes a palm
//   is Cancelled and stays ignored until its tracking id ends.
// - Page keys (KEY_PAGEDOWN, KEY_NEXT, KEY_NEXTSONG forward; KEY_PAGEUP, KEY_PREVIOUS,
//   KEY_PREVIOUSSONG back): KeyForward/KeyBack on press (value 1) only; autorepeat (value 2)
//   and release are ignored, so a held key turns one leaf.
// - SYN_DROPPED: everything up to and including the next SYN_REPORT is discarded; then
//   takeResync() is true once, and a device re-reads its state and calls resync(), which emits
//   the difference (a contact whose slot kept its tracking id stays down, at most a Move; ended
//   or changed ids give Up, or Up then Down). A recording has no state to re-read: the decoder
//   goes on from what it knows.
// - At most kTouchSlots contacts are followed at once (output slots 0..9, the device slot's
//   number when free); more are ignored until one lifts.
// Fixed-size state: no allocation after construction.
#include <array>
#include <cstdint>
#include <span>

#include "input/touch_event.h"
#include "platform/linux/evdev/evdev_types.h"
#include "platform/linux/evdev/touch_input.h"

namespace folio::platform::evdev {

// Where an event goes within one decoded frame: lifts and cancels first, then moves, then downs,
// then page keys (so a slot freed and taken again in one frame reads as up, then down). The
// decoder emits frames in this order and synth groups a script's events into frames by it.
inline int frameOrder(input::TouchKind k) {
  switch (k) {
    case input::TouchKind::Up:
    case input::TouchKind::Cancel: return 0;
    case input::TouchKind::Move: return 1;
    case input::TouchKind::Down: return 2;
    default: return 3;
  }
}

class TouchDecoder {
 public:
  TouchDecoder(const DeviceCaps& caps, const PanelTransform& transform);

  // t_ms of an event = (t_us - origin_us) / 1000. Default 0.
  void setOriginUs(std::int64_t origin_us) { origin_us_ = origin_us; }

  // One raw event; returns the touch events it completes (empty but at SYN_REPORT), valid until
  // the next call on this decoder.
  std::span<const input::TouchEvent> feed(const RawEvent& e);
  // True once after the SYN_REPORT that ends a SYN_DROPPED section.
  bool takeResync() {
    const bool r = resync_pending_;
    resync_pending_ = false;
    return r;
  }
  // The device's state re-read after SYN_DROPPED (or on open): emits the difference at t_us.
  std::span<const input::TouchEvent> resync(const DeviceState& state, std::int64_t t_us);
  // The device is gone: Cancel every contact down, forget all state (a later resync() starts
  // from nothing, so contacts still down then are new Downs).
  std::span<const input::TouchEvent> cancelAll(std::int64_t t_us);

  Protocol protocol() const { return protocol_; }
  int slotCount() const { return num_slots_; }  // protocol B: device slots followed
  int contactsDown() const;                     // output slots currently down

 private:
  struct Axis {
    double min = 0.0, range = 0.0;  // range <= 0: degenerate (0.5)
  };
  struct Slot {  // protocol B: one device slot
    std::int32_t v[kMtAxisCount] = {-1, 0, 0, 0, 0, 0, 0};
    bool ended = false;  // its contact ended in this frame (id N -> -1 or N -> M)
    std::int32_t ended_x = 0, ended_y = 0;
    bool palm = false;  // the current contact was a palm: ignored until its id ends
    int out = -1;       // output slot while down
    float ox = 0.0f, oy = 0.0f;
  };
  struct AContact {  // protocol A: one contact of the frame being read
    std::int32_t x = 0, y = 0, tid = -1, tool = MT_TOOL_FINGER, pressure = 0, distance = 0, major = 1;
    bool has_x = false, has_y = false, has_tid = false, has_pressure = false, has_major = false;
  };
  struct ALive {  // protocol A: a contact followed from frame to frame
    int out = -1;
    std::int32_t tid = -1;
    float ox = 0.0f, oy = 0.0f;  // last emitted position
    double nx = 0.0, ny = 0.0;   // untransformed normalized position, for matching
  };
  struct Single {  // single touch
    std::int32_t x = 0, y = 0, pressure = 0;
    int out = -1;
    float ox = 0.0f, oy = 0.0f;
  };

  void push(input::TouchKind kind, int slot, float x, float y);
  double stamp(std::int64_t t_us);
  void resetFrame();
  void setTrackingId(Slot& s, std::int32_t id);
  void endAContact();
  std::span<const input::TouchEvent> frameEnd(std::int64_t t_us);
  void emitB();
  void emitA();
  void emitSingle();
  // An emitted contact (out >= 0, last at ox, oy) this frame: Up when it no longer touches,
  // else Move when it moved.
  void follow(int& out, float& ox, float& oy, bool touching, float x, float y);
  void flushKeys();
  void orderAndStamp(double t_ms);

  bool slotContact(const Slot& s) const;
  bool aContact(const AContact& c) const;
  bool singleContact() const;
  int alloc(int preferred);
  void release(int out) { used_ &= ~(1u << out); }
  void normalize(std::int32_t rx, std::int32_t ry, float& x, float& y) const;
  static double norm(std::int32_t v, const Axis& a);

  Protocol protocol_;
  PanelTransform transform_;
  Axis ax_, ay_;
  bool has_mt_pressure_, has_mt_distance_, has_mt_major_, has_btn_touch_, has_btn_left_, has_pressure_;
  bool has_mt_tid_;
  std::bitset<kMtAxisCount> mt_has_;
  int num_slots_ = 0;
  int cur_slot_ = 0;  // -1: out of range, events ignored until the next ABS_MT_SLOT
  std::array<Slot, kMaxDeviceSlots> slots_{};
  // protocol A
  std::array<AContact, kMaxDeviceSlots> frame_{};
  int frame_count_ = 0;
  AContact cur_{};
  bool cur_any_ = false;
  bool frame_touched_ = false;  // the frame had MT data, SYN_MT_REPORT or BTN_TOUCH
  bool frame_empty_ = true;     // nothing at all since the last SYN_REPORT
  bool touch_up_in_frame_ = false;
  std::int32_t last_ax_ = 0, last_ay_ = 0;
  std::array<ALive, input::kTouchSlots> live_{};
  int live_count_ = 0;
  // single touch and buttons
  Single st_{};
  bool btn_touch_ = false, btn_left_ = false;
  // page keys pressed since the last emitted frame (+1 / -1)
  std::array<std::int8_t, 16> keys_{};
  int key_count_ = 0;
  std::bitset<KEY_CNT> key_state_;

  bool dropping_ = false;
  bool resync_pending_ = false;
  std::int64_t origin_us_ = 0;
  double last_t_ms_ = 0.0;
  bool any_time_ = false;
  unsigned used_ = 0;  // output slots in use (bit i)
  std::array<input::TouchEvent, 4 * input::kTouchSlots + 16> out_{};
  int out_count_ = 0;
};

}  // namespace folio::platform::evdev
