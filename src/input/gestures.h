#pragma once
// Gesture recognition: touch events -> the reader's intents (grab, drag, release, cancel, tap,
// second-finger swipe, long-press growth, page keys). Thresholds are millimetres on the screen,
// converted through its size in pixels and its density. Pure: no simulation, no camera, no OS;
// fixed-size state, no allocation.
//
// Rules (defaults in GestureOptions):
//  - The first contact that lands while none is down is the primary. It is pending until it
//    moves more than pan_mm from where it landed: then Grab (at the landing point) and Drag (at
//    the current point) follow, and every later move is a Drag. Lifting it after a Grab or a
//    HoldGrow gives Release; Cancel (TouchKind::Cancel) gives Cancel.
//  - Tap: the primary lifts within tap_mm of where it landed and within tap_ms, with no Grab or
//    HoldGrow: Tap at the landing point. A tap whose landing is within bounce_ms and bounce_mm of
//    the previous tap's lift is a bounce and gives nothing at all.
//  - Long press: the primary stays within hold_mm for hold_ms: HoldGrow with leaves = 1; then one
//    more leaf every grow_ms while it stays (HoldGrow leaves = 2, 3, ...; the reader caps it at
//    the block). Moving past pan_mm afterwards gives Grab + Drag as above (the grip keeps its
//    leaves); lifting without moving gives Release.
//  - Second finger: a contact that lands while the primary is down. Once it has moved at least
//    swipe_mm from its landing point within swipe_ms of landing, one Swipe (x0, y0 = landing
//    point, x, y = current point); at most one Swipe per contact. It never grabs, and it never
//    changes what the primary does. A third or later contact is ignored entirely. When the
//    primary lifts first, the remaining contacts are ignored until every contact is up.
//  - KeyForward / KeyBack events give PageForward / PageBack.
//  - Events with a slot out of range, or a non-finite or out-of-[0,1] position, are dropped
//    (a Down that is dropped starts no contact; its later Move/Up are ignored).
#include <cstdint>

#include "input/touch_event.h"

namespace folio::input {

struct GestureOptions {
  int screen_width_px = 1872;   // the screen the normalized coordinates span
  int screen_height_px = 1404;
  float dpi = 300.0f;           // pixels per inch (1872x1404 e-ink panels: ~300)
  float pan_mm = 4.0f;          // a pending touch becomes a drag past this
  float tap_mm = 3.0f;          // a tap stays within this ...
  float tap_ms = 400.0f;        // ... and lifts within this
  float bounce_ms = 150.0f;     // a tap landing this soon ...
  float bounce_mm = 5.0f;       // ... and this close to the previous tap's lift is a bounce
  float swipe_mm = 10.0f;       // a second finger's swipe covers at least this ...
  float swipe_ms = 500.0f;      // ... within this of landing
  float hold_ms = 500.0f;       // a long press starts after this ...
  float hold_mm = 2.0f;         // ... staying within this
  float grow_ms = 100.0f;       // then the grip grows one leaf per this
};

enum class IntentKind {
  Grab,         // the primary starts dragging: pick at (x, y) = its landing point
  Drag,         // the primary is at (x, y)
  Release,      // the primary lifted after Grab or HoldGrow (with its velocity)
  Cancel,       // the primary's contact was cancelled after Grab or HoldGrow (no velocity)
  Tap,          // a tap at (x, y)
  Swipe,        // a second finger swiped from (x0, y0) to (x, y)
  HoldGrow,     // a long press: the grip is now `leaves` leaves (x, y = landing point)
  PageForward,  // a page key
  PageBack,
};

struct Intent {
  IntentKind kind = IntentKind::Drag;
  double t_ms = 0.0;
  float x = 0.0f, y = 0.0f;    // normalized screen coordinates (see IntentKind)
  float x0 = 0.0f, y0 = 0.0f;  // Swipe: where the second finger landed
  int leaves = 0;              // HoldGrow: grip size
};

class GestureRecognizer {
 public:
  static constexpr int kMaxIntentsPerCall = 4;  // feed()/advance() never write more than this

  explicit GestureRecognizer(const GestureOptions& options = {});

  // Feeds one event (time non-decreasing; an earlier time is treated as the last one seen).
  // Writes the intents it causes into out (room for kMaxIntentsPerCall); returns how many.
  // Timers due before the event's time fire first (as advance(e.t_ms) would).
  int feed(const TouchEvent& e, Intent* out);
  // Time passes without an event: fires the long-press timers due up to now_ms.
  int advance(double now_ms, Intent* out);
  // The next time advance() would give an intent, or -1 when no timer is pending (a loop at
  // rest sleeps until input then).
  double nextDeadlineMs() const;

  bool anyContact() const;      // some contact is down
  bool primaryActive() const;   // the primary has given Grab or HoldGrow and not yet lifted
  std::int64_t contacts() const { return contacts_; }  // distinct contacts seen (Downs accepted)
  const GestureOptions& options() const { return o_; }

  // Millimetres between two normalized points on this screen.
  float distanceMm(float ax, float ay, float bx, float by) const;

 private:
  GestureOptions o_;
  std::int64_t contacts_ = 0;
  // (state of the implementation)
};

}  // namespace folio::input
