#include "input/gestures.h"

#include <algorithm>
#include <cmath>

namespace folio::input {

namespace {

constexpr float kMmPerInch = 25.4f;
// HoldGrow counts stay far from int overflow however long a contact rests (a phantom contact
// that never lifts is a known panel fault).
constexpr int kMaxLeaves = 1 << 24;

bool validPosition(float x, float y) {
  return std::isfinite(x) && std::isfinite(y) && x >= 0.0f && x <= 1.0f && y >= 0.0f && y <= 1.0f;
}

bool touchKind(TouchKind k) { return k != TouchKind::KeyForward && k != TouchKind::KeyBack; }

// Options the arithmetic can live with: a size and density that make millimetres finite,
// thresholds that are finite and not negative (else the default), and a growth step that
// cannot make the timer fire without end.
GestureOptions sane(GestureOptions o) {
  const GestureOptions d;
  o.screen_width_px = std::max(o.screen_width_px, 1);
  o.screen_height_px = std::max(o.screen_height_px, 1);
  if (!(std::isfinite(o.dpi) && o.dpi > 0.0f)) o.dpi = d.dpi;
  float GestureOptions::*thresholds[] = {&GestureOptions::pan_mm,    &GestureOptions::tap_mm,
                                         &GestureOptions::tap_ms,    &GestureOptions::bounce_ms,
                                         &GestureOptions::bounce_mm, &GestureOptions::swipe_mm,
                                         &GestureOptions::swipe_ms,  &GestureOptions::hold_ms,
                                         &GestureOptions::hold_mm,   &GestureOptions::grow_ms};
  for (auto m : thresholds)
    if (!(std::isfinite(o.*m) && o.*m >= 0.0f)) o.*m = d.*m;
  o.grow_ms = std::max(o.grow_ms, 1.0f);
  return o;
}

}  // namespace

// Fixed room for the intents of one call (the caller's array of kMaxIntentsPerCall). The rules
// give at most four (HoldGrow, Grab, Drag, Release: a lift that moves past pan_mm after the
// hold was due); a fifth would overwrite the last rather than write past the array.
struct GestureRecognizer::Sink {
  Intent* out;
  int n = 0;
  Intent& push(IntentKind kind, double t, float x, float y) {
    Intent& i = out[n < kMaxIntentsPerCall ? n++ : kMaxIntentsPerCall - 1];
    i = Intent{};
    i.kind = kind;
    i.t_ms = t;
    i.x = x;
    i.y = y;
    return i;
  }
};

GestureRecognizer::GestureRecognizer(const GestureOptions& options) : o_(sane(options)) {}

float GestureRecognizer::distanceMm(float ax, float ay, float bx, float by) const {
  const float dx = (bx - ax) * float(o_.screen_width_px);
  const float dy = (by - ay) * float(o_.screen_height_px);
  return std::hypot(dx, dy) * kMmPerInch / o_.dpi;
}

bool GestureRecognizer::anyContact() const { return down() > 0; }

bool GestureRecognizer::primaryActive() const { return primary_ >= 0 && phase_ != Phase::Pending; }

void GestureRecognizer::limitGrowth(int max_leaves) {
  if (primary_ >= 0) limit_ = std::max(max_leaves, 1);
}

int GestureRecognizer::down() const {
  int n = 0;
  for (const Contact& c : c_) n += c.role != Role::None;
  return n;
}

double GestureRecognizer::time(double t_ms) const {
  if (!std::isfinite(t_ms)) return have_time_ ? now_ms_ : 0.0;
  return have_time_ ? std::max(t_ms, now_ms_) : t_ms;
}

double GestureRecognizer::nextDeadlineMs() const {
  if (primary_ < 0 || phase_ == Phase::Dragging || !still_) return -1.0;
  if (limit_ > 0 && leaves_ >= limit_) return -1.0;
  if (leaves_ >= kMaxLeaves) return -1.0;
  // Leaf k is due at landing + hold_ms + (k - 1) grow_ms: computed, never accumulated.
  return c_[std::size_t(primary_)].t0 + double(o_.hold_ms) + double(leaves_) * double(o_.grow_ms);
}

void GestureRecognizer::fireTimers(double t, Sink& out) {
  const double due = nextDeadlineMs();
  if (due < 0.0 || due > t) return;
  const int cap = limit_ > 0 ? std::min(limit_, kMaxLeaves) : kMaxLeaves;
  const double steps = std::floor((t - due) / double(o_.grow_ms)) + 1.0;
  leaves_ = int(std::min(double(leaves_) + steps, double(cap)));
  phase_ = Phase::Holding;
  const Contact& p = c_[std::size_t(primary_)];
  const double at = p.t0 + double(o_.hold_ms) + double(leaves_ - 1) * double(o_.grow_ms);
  out.push(IntentKind::HoldGrow, at, p.x0, p.y0).leaves = leaves_;
}

int GestureRecognizer::advance(double now_ms, Intent* out) {
  if (!std::isfinite(now_ms)) return 0;
  Sink sink{out};
  const double t = time(now_ms);
  now_ms_ = t;
  have_time_ = true;
  fireTimers(t, sink);
  return sink.n;
}

int GestureRecognizer::feed(const TouchEvent& e, Intent* out) {
  Sink sink{out};
  if (touchKind(e.kind)) {
    if (e.slot < 0 || e.slot >= kTouchSlots) return 0;
    const bool is_down = c_[std::size_t(e.slot)].role != Role::None;
    const bool positioned = validPosition(e.x, e.y);
    if ((e.kind == TouchKind::Down || e.kind == TouchKind::Move) && !positioned) return 0;
    if (e.kind != TouchKind::Down && !is_down) return 0;
  }
  const double t = time(e.t_ms);
  now_ms_ = t;
  have_time_ = true;
  fireTimers(t, sink);

  switch (e.kind) {
    case TouchKind::KeyForward:
      sink.push(IntentKind::PageForward, t, 0.0f, 0.0f);
      break;
    case TouchKind::KeyBack:
      sink.push(IntentKind::PageBack, t, 0.0f, 0.0f);
      break;
    case TouchKind::Down: {
      if (c_[std::size_t(e.slot)].role != Role::None) end(e.slot, true, t, sink);  // a missed lift
      const int others = down();
      Contact& c = c_[std::size_t(e.slot)];
      c = Contact{};
      c.t0 = t;
      c.x0 = c.x = e.x;
      c.y0 = c.y = e.y;
      ++contacts_;
      if (others == 0) {
        c.role = Role::Primary;
        primary_ = e.slot;
        phase_ = Phase::Pending;
        still_ = true;
        leaves_ = 0;
        limit_ = 0;
      } else {
        // Only the first finger after the primary is a second finger; with the primary gone
        // (others still down) nothing new counts.
        c.role = primary_ >= 0 && others == 1 ? Role::Second : Role::Ignored;
      }
      break;
    }
    case TouchKind::Move:
      move(e.slot, e.x, e.y, t, sink);
      break;
    case TouchKind::Up: {
      const Contact& c = c_[std::size_t(e.slot)];
      if (validPosition(e.x, e.y) && (e.x != c.x || e.y != c.y)) move(e.slot, e.x, e.y, t, sink);
      end(e.slot, false, t, sink);
      break;
    }
    case TouchKind::Cancel:
      end(e.slot, true, t, sink);
      break;
  }
  return sink.n;
}

void GestureRecognizer::move(int slot, float x, float y, double t, Sink& out) {
  Contact& c = c_[std::size_t(slot)];
  c.x = x;
  c.y = y;
  const float d = distanceMm(c.x0, c.y0, x, y);
  c.far_mm = std::max(c.far_mm, d);
  switch (c.role) {
    case Role::Primary:
      if (phase_ == Phase::Dragging) {
        out.push(IntentKind::Drag, t, x, y);
        break;
      }
      if (d > o_.hold_mm) still_ = false;
      if (d > o_.pan_mm) {
        out.push(IntentKind::Grab, t, c.x0, c.y0);
        out.push(IntentKind::Drag, t, x, y);
        phase_ = Phase::Dragging;
      }
      break;
    case Role::Second:
      if (!c.swiped && t - c.t0 <= double(o_.swipe_ms) && d >= o_.swipe_mm) {
        Intent& s = out.push(IntentKind::Swipe, t, x, y);
        s.x0 = c.x0;
        s.y0 = c.y0;
        c.swiped = true;
      }
      break;
    case Role::Ignored:
    case Role::None:
      break;
  }
}

void GestureRecognizer::end(int slot, bool cancelled, double t, Sink& out) {
  Contact& c = c_[std::size_t(slot)];
  if (c.role == Role::Primary) {
    if (phase_ != Phase::Pending) {
      out.push(cancelled ? IntentKind::Cancel : IntentKind::Release, t, c.x, c.y);
      have_tap_ = false;
    } else if (!cancelled && c.far_mm <= o_.tap_mm && t - c.t0 <= double(o_.tap_ms)) {
      const bool bounce = have_tap_ && c.t0 - tap_lift_ms_ <= double(o_.bounce_ms) &&
                          distanceMm(tap_x_, tap_y_, c.x0, c.y0) <= o_.bounce_mm;
      if (!bounce) out.push(IntentKind::Tap, t, c.x0, c.y0);
      have_tap_ = true;
      tap_lift_ms_ = t;
      tap_x_ = c.x;
      tap_y_ = c.y;
    } else {
      have_tap_ = false;
    }
    primary_ = -1;
    phase_ = Phase::Pending;
    leaves_ = 0;
    limit_ = 0;
    // The rest are ignored until every contact is up.
    for (Contact& o : c_)
      if (&o != &c && o.role != Role::None) o.role = Role::Ignored;
  }
  c.role = Role::None;
}

}  // namespace folio::input
