#pragma once
// Gesture recognition: touch events -> the reader's intents (grab, drag, release, cancel, tap,
// second-finger swipe, long-press growth, page keys). Thresholds are millimetres on the screen,
// converted through its size in pixels and its density. Pure: no simulation, no camera, no OS;
// fixed-size state, no allocation.
//
// Rules (defaults in GestureOptions; distances from the landing point, thresholds inclusive
// unless "more than"):
//  - The first contact that lands while none is down is the primary. It is pending until it
//    moves more than pan_mm from where it landed: then Grab (at the landing point) and Drag (at
//    the current point) follow, and every later move is a Drag. Lifting it after a Grab or a
//    HoldGrow gives Release; Cancel (TouchKind::Cancel) gives Cancel. A pending primary that is
//    cancelled gives nothing.
//  - Tap: the primary lifts within tap_ms of landing, has never been farther than tap_mm from
//    where it landed, and gave no Grab or HoldGrow: Tap at the landing point. A tap whose
//    landing is within bounce_ms and bounce_mm of the previous tap's lift is a bounce and gives
//    nothing at all; a bounce counts as the previous tap for the next one (chatter gives one
//    Tap), and a primary that ends any other way forgets the previous tap.
//  - Long press: the primary stays within hold_mm for hold_ms: HoldGrow with leaves = 1 (at
//    landing + hold_ms); then one more leaf every grow_ms while it still stays within hold_mm
//    (leaves = k at landing + hold_ms + (k-1) grow_ms; the reader caps it at the block through
//    limitGrowth()). When several steps fall due in one call they give one HoldGrow with the
//    latest count. Moving past pan_mm afterwards gives Grab + Drag as above (the grip keeps its
//    leaves); lifting without that gives Release.
//  - Second finger: a contact that lands while the primary is down and no other contact is.
//    Once it has moved at least swipe_mm from its landing point within swipe_ms of landing, one
//    Swipe (x0, y0 = landing point, x, y = current point); at most one Swipe per contact. It
//    never grabs, and it never changes what the primary does. A third or later contact (one
//    that lands while two are down) is ignored entirely. When the primary lifts or is
//    cancelled first, the remaining contacts are ignored until every contact is up.
//  - KeyForward / KeyBack events give PageForward / PageBack, whatever the contacts do.
//  - Events with a slot out of range, a Down or Move with a non-finite or out-of-[0,1]
//    position, and a Move/Up/Cancel for a slot that is not down are dropped: they change
//    nothing, not even the time (a Down that is dropped starts no contact; its later Move/Up
//    are ignored). An Up or Cancel with a bad position still ends its contact, at its last
//    position. An Up at a new position moves the contact there first (as a Move would).
//    A Down on a slot that is already down cancels the old contact first.
//  - Time: an event earlier than the last time seen (or with a non-finite time) counts as the
//    last time seen; advance() moves that time too.
#include <array>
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
  float grow_ms = 100.0f;       // then the grip grows one leaf per this (at least 1 ms)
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

  // Options that make no sense fall back: a size below 1 px to 1, a dpi that is not positive
  // or a threshold that is negative or not finite to its default, grow_ms to at least 1 ms
  // (options() returns what is used).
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

  // The long press in progress grows to at most max_leaves (>= 1; the reader's block), so a
  // finger resting on the page stops the timer instead of waking the loop every grow_ms.
  // Holds for the current primary only; a new primary grows without limit until told.
  void limitGrowth(int max_leaves);

 private:
  enum class Role : std::uint8_t { None, Primary, Second, Ignored };
  enum class Phase : std::uint8_t { Pending, Holding, Dragging };
  struct Contact {
    Role role = Role::None;
    double t0 = 0.0;           // landing time
    float x0 = 0.0f, y0 = 0.0f;  // landing point
    float x = 0.0f, y = 0.0f;    // last position
    float far_mm = 0.0f;       // farthest it has been from the landing point
    bool swiped = false;
  };
  struct Sink;

  void fireTimers(double t, Sink& out);
  void move(int slot, float x, float y, double t, Sink& out);
  void end(int slot, bool cancelled, double t, Sink& out);
  double time(double t_ms) const;
  int down() const;

  GestureOptions o_;
  std::int64_t contacts_ = 0;
  std::array<Contact, kTouchSlots> c_{};
  double now_ms_ = 0.0;
  bool have_time_ = false;
  int primary_ = -1;           // slot of the primary, -1 when none is down
  Phase phase_ = Phase::Pending;
  bool still_ = true;          // the primary has stayed within hold_mm (it may still grow)
  int leaves_ = 0;             // HoldGrow count given so far
  int limit_ = 0;              // growth limit, 0 = none
  bool have_tap_ = false;      // the previous tap (for bounces)
  double tap_lift_ms_ = 0.0;
  float tap_x_ = 0.0f, tap_y_ = 0.0f;
};

}  // namespace folio::input
