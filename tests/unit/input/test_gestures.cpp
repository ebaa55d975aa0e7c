// Gesture recognition (src/input/gestures.h): every rule at and just beyond its threshold, with
// the exact intent sequence asserted. Positions are written in millimetres from a point on the
// screen and converted through the screen's size and density, as the recognizer measures them.
#include "input/gestures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/alloc_counter.h"

namespace folio::input {
namespace {

const char* name(IntentKind k) {
  switch (k) {
    case IntentKind::Grab: return "Grab";
    case IntentKind::Drag: return "Drag";
    case IntentKind::Release: return "Release";
    case IntentKind::Cancel: return "Cancel";
    case IntentKind::Tap: return "Tap";
    case IntentKind::Swipe: return "Swipe";
    case IntentKind::HoldGrow: return "HoldGrow";
    case IntentKind::PageForward: return "PageForward";
    case IntentKind::PageBack: return "PageBack";
  }
  return "?";
}

// Drives a recognizer and keeps every intent; positions in mm from an origin on the screen.
class Harness {
 public:
  explicit Harness(GestureOptions o = {}, float origin_x = 0.5f, float origin_y = 0.5f)
      : g(o), ox_(origin_x), oy_(origin_y) {}

  float nx(float mm) const { return ox_ + mm * g.options().dpi / 25.4f / float(g.options().screen_width_px); }
  float ny(float mm) const { return oy_ + mm * g.options().dpi / 25.4f / float(g.options().screen_height_px); }
  // Back from normalized to mm from the origin (for comparing screens).
  float mmX(float x) const { return (x - ox_) * float(g.options().screen_width_px) * 25.4f / g.options().dpi; }
  float mmY(float y) const { return (y - oy_) * float(g.options().screen_height_px) * 25.4f / g.options().dpi; }

  std::string raw(TouchKind kind, double t, int slot, float x, float y) {
    Intent out[GestureRecognizer::kMaxIntentsPerCall];
    const int n = g.feed(TouchEvent{t, kind, slot, x, y}, out);
    return keep(out, n);
  }
  std::string down(double t, float xmm = 0, float ymm = 0, int slot = 0) {
    return raw(TouchKind::Down, t, slot, nx(xmm), ny(ymm));
  }
  std::string move(double t, float xmm, float ymm = 0, int slot = 0) {
    return raw(TouchKind::Move, t, slot, nx(xmm), ny(ymm));
  }
  std::string up(double t, float xmm = 0, float ymm = 0, int slot = 0) {
    return raw(TouchKind::Up, t, slot, nx(xmm), ny(ymm));
  }
  std::string cancel(double t, int slot = 0) { return raw(TouchKind::Cancel, t, slot, 0.0f, 0.0f); }
  std::string key(double t, bool forward) {
    return raw(forward ? TouchKind::KeyForward : TouchKind::KeyBack, t, 0, 0.0f, 0.0f);
  }
  std::string advance(double t) {
    Intent out[GestureRecognizer::kMaxIntentsPerCall];
    return keep(out, g.advance(t, out));
  }
  // Everything since construction, one intent per word.
  std::string all() const { return describe(log); }

  static std::string describe(const std::vector<Intent>& v) {
    std::ostringstream s;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k) s << ' ';
      s << name(v[k].kind) << '@' << v[k].t_ms;
      if (v[k].kind == IntentKind::HoldGrow) s << 'x' << v[k].leaves;
    }
    return s.str();
  }

  GestureRecognizer g;
  std::vector<Intent> log;

 private:
  std::string keep(const Intent* out, int n) {
    EXPECT_LE(n, GestureRecognizer::kMaxIntentsPerCall);
    std::vector<Intent> now(out, out + n);
    log.insert(log.end(), now.begin(), now.end());
    return describe(now);
  }
  float ox_, oy_;
};

// ---------------------------------------------------------------- conversions

TEST(Gestures, MillimetresThroughSizeAndDpi) {
  const GestureRecognizer g;  // 1872x1404 at 300 dpi
  EXPECT_NEAR(g.distanceMm(0.0f, 0.0f, 300.0f / 1872.0f, 0.0f), 25.4f, 1e-3f);
  EXPECT_NEAR(g.distanceMm(0.0f, 0.0f, 0.0f, 300.0f / 1404.0f), 25.4f, 1e-3f);
  EXPECT_NEAR(g.distanceMm(0.0f, 0.0f, 180.0f / 1872.0f, 240.0f / 1404.0f), 25.4f, 1e-3f);  // 3-4-5
  GestureOptions o;
  o.dpi = 150.0f;
  EXPECT_NEAR(GestureRecognizer(o).distanceMm(0.0f, 0.0f, 300.0f / 1872.0f, 0.0f), 50.8f, 1e-3f);
}

TEST(Gestures, NonsenseOptionsFallBack) {
  GestureOptions o;
  o.screen_width_px = 0;
  o.screen_height_px = -5;
  o.dpi = 0.0f;
  o.pan_mm = std::numeric_limits<float>::quiet_NaN();
  o.tap_ms = -1.0f;
  o.hold_ms = std::numeric_limits<float>::infinity();
  o.grow_ms = 0.0f;
  const GestureRecognizer g(o);
  const GestureOptions d;
  EXPECT_EQ(g.options().screen_width_px, 1);
  EXPECT_EQ(g.options().screen_height_px, 1);
  EXPECT_EQ(g.options().dpi, d.dpi);
  EXPECT_EQ(g.options().pan_mm, d.pan_mm);
  EXPECT_EQ(g.options().tap_ms, d.tap_ms);
  EXPECT_EQ(g.options().hold_ms, d.hold_ms);
  EXPECT_EQ(g.options().grow_ms, 1.0f);
}

// ---------------------------------------------------------------- pan and drag

TEST(Gestures, PanThreshold) {
  Harness h;
  EXPECT_EQ(h.down(0), "");
  EXPECT_EQ(h.move(20, 3.9f), "");  // 3.9 mm: still pending
  EXPECT_FALSE(h.g.primaryActive());
  EXPECT_EQ(h.move(40, 4.1f), "Grab@40 Drag@40");
  EXPECT_TRUE(h.g.primaryActive());
  // Grab at the landing point, Drag at the current one.
  ASSERT_EQ(h.log.size(), 2u);
  EXPECT_FLOAT_EQ(h.log[0].x, h.nx(0));
  EXPECT_FLOAT_EQ(h.log[0].y, h.ny(0));
  EXPECT_FLOAT_EQ(h.log[1].x, h.nx(4.1f));
  EXPECT_EQ(h.move(60, 4.0f), "Drag@60");  // every later move drags, even back inside
  EXPECT_EQ(h.move(80, 0.0f), "Drag@80");
  EXPECT_EQ(h.up(100, 0.0f), "Release@100");
  EXPECT_FALSE(h.g.anyContact());
  EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
}

TEST(Gestures, PanThresholdIsADistanceInAnyDirection) {
  Harness h;
  h.down(0);
  EXPECT_EQ(h.move(10, -2.8f, 2.8f), "");  // 3.96 mm diagonally
  EXPECT_EQ(h.move(20, -3.0f, 3.0f), "Grab@20 Drag@20");  // 4.24 mm
}

TEST(Gestures, ReleaseAtTheLiftPoint) {
  Harness h;
  h.down(0);
  h.move(10, 10.0f);
  // The lift carries a new position: the contact moves there first.
  EXPECT_EQ(h.up(20, 12.0f), "Drag@20 Release@20");
  EXPECT_FLOAT_EQ(h.log.back().x, h.nx(12.0f));
  EXPECT_EQ(h.all(), "Grab@10 Drag@10 Drag@20 Release@20");
}

TEST(Gestures, AMoveAndLiftInOneEventStillGrabs) {
  Harness h;
  h.down(0);
  EXPECT_EQ(h.up(50, 6.0f), "Grab@50 Drag@50 Release@50");
}

// ---------------------------------------------------------------- tap

TEST(Gestures, TapDistance) {
  Harness h;
  h.down(0);
  EXPECT_EQ(h.up(100, 2.9f), "Tap@100");
  EXPECT_FLOAT_EQ(h.log.back().x, h.nx(0));  // at the landing point
  EXPECT_FLOAT_EQ(h.log.back().y, h.ny(0));
  h.down(1000);
  EXPECT_EQ(h.up(1100, 3.1f), "");
  h.down(2000);
  EXPECT_EQ(h.move(2050, 0.0f, 2.9f), "");
  EXPECT_EQ(h.up(2100, 0.0f, 2.9f), "Tap@2100");
}

TEST(Gestures, TapMustStayWithinItsDistance) {
  // Out to 3.5 mm and back: lifts where it landed, but it was not a tap.
  Harness h;
  h.down(0);
  EXPECT_EQ(h.move(50, 3.5f), "");
  EXPECT_EQ(h.move(100, 0.0f), "");
  EXPECT_EQ(h.up(150, 0.0f), "");
  EXPECT_EQ(h.all(), "");
}

TEST(Gestures, TapDuration) {
  Harness h;
  h.down(0);
  EXPECT_EQ(h.up(399), "Tap@399");
  h.down(1000);
  EXPECT_EQ(h.up(1401), "");
  h.down(2000);
  EXPECT_EQ(h.up(2400), "Tap@2400");  // inclusive
  EXPECT_EQ(h.all(), "Tap@399 Tap@2400");
}

TEST(Gestures, BounceIsIgnored) {
  Harness h;
  h.down(0);
  EXPECT_EQ(h.up(80), "Tap@80");
  h.down(80 + 149, 4.9f);  // lands 149 ms after the lift, 4.9 mm from it
  EXPECT_EQ(h.up(80 + 200, 4.9f), "");
  EXPECT_EQ(h.all(), "Tap@80");
}

TEST(Gestures, BounceThresholds) {
  {
    Harness h;  // 151 ms later: a tap
    h.down(0);
    h.up(80);
    h.down(80 + 151);
    EXPECT_EQ(h.up(80 + 200), "Tap@280");
    EXPECT_EQ(h.all(), "Tap@80 Tap@280");
  }
  {
    Harness h;  // 150 ms later: still a bounce (inclusive)
    h.down(0);
    h.up(80);
    h.down(80 + 150);
    EXPECT_EQ(h.up(80 + 200), "");
  }
  {
    Harness h;  // 5.1 mm away: a tap
    h.down(0);
    h.up(80);
    h.down(100, 5.1f);
    EXPECT_EQ(h.up(150, 5.1f), "Tap@150");
  }
  {
    Harness h;  // measured from the lift point, not the first landing
    h.down(0);
    h.up(80, 2.5f);
    h.down(100, 7.0f);  // 7 mm from the landing, 4.5 mm from the lift
    EXPECT_EQ(h.up(150, 7.0f), "");
  }
}

TEST(Gestures, DoubleTapTwoHundredMsLaterIsTwoTaps) {
  Harness h;
  h.down(0);
  h.up(90);
  h.down(290);
  h.up(380);
  EXPECT_EQ(h.all(), "Tap@90 Tap@380");
}

TEST(Gestures, ChatterGivesOneTap) {
  // Each bounce counts as the previous tap for the next one.
  Harness h;
  for (int k = 0; k < 4; ++k) {
    h.down(k * 200);
    h.up(k * 200 + 60);
  }
  EXPECT_EQ(h.all(), "Tap@60");
}

TEST(Gestures, ADragForgetsThePreviousTap) {
  Harness h;
  h.down(0);
  h.up(50);
  h.down(60);
  h.move(70, 5.0f);
  h.up(80, 5.0f);
  h.down(100);  // 50 ms after the tap's lift, but a drag came between
  h.up(150);
  EXPECT_EQ(h.all(), "Tap@50 Grab@70 Drag@70 Release@80 Tap@150");
}

TEST(Gestures, ABounceThatDragsIsADrag) {
  Harness h;
  h.down(0);
  h.up(50);
  h.down(100);
  EXPECT_EQ(h.move(120, 5.0f), "Grab@120 Drag@120");
}

// ---------------------------------------------------------------- long press

TEST(Gestures, LongPressGrowthAtExactTimes) {
  Harness h;
  h.down(1000);
  EXPECT_EQ(h.g.nextDeadlineMs(), 1500.0);
  EXPECT_EQ(h.advance(1499), "");
  EXPECT_FALSE(h.g.primaryActive());
  EXPECT_EQ(h.advance(1500), "HoldGrow@1500x1");
  EXPECT_TRUE(h.g.primaryActive());
  EXPECT_EQ(h.g.nextDeadlineMs(), 1600.0);
  EXPECT_EQ(h.advance(1599), "");
  EXPECT_EQ(h.advance(1600), "HoldGrow@1600x2");
  EXPECT_EQ(h.advance(1700), "HoldGrow@1700x3");
  // Several steps due at once: one HoldGrow with the latest count, at its due time.
  EXPECT_EQ(h.advance(2050), "HoldGrow@2000x6");
  EXPECT_EQ(h.g.nextDeadlineMs(), 2100.0);
  EXPECT_EQ(h.advance(2050), "");
  EXPECT_EQ(h.up(2060), "Release@2060");
  EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
  ASSERT_EQ(h.log.size(), 5u);
  EXPECT_FLOAT_EQ(h.log[0].x, h.nx(0));  // HoldGrow at the landing point
  EXPECT_EQ(h.all(), "HoldGrow@1500x1 HoldGrow@1600x2 HoldGrow@1700x3 HoldGrow@2000x6 Release@2060");
}

TEST(Gestures, LongPressWithinHoldDistance) {
  {
    Harness h;
    h.down(0);
    EXPECT_EQ(h.move(300, 1.9f), "");
    EXPECT_EQ(h.advance(500), "HoldGrow@500x1");
  }
  {
    Harness h;
    h.down(0);
    EXPECT_EQ(h.move(300, 2.1f), "");  // past hold_mm: no long press for this contact ...
    EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
    EXPECT_EQ(h.move(350, 0.0f), "");  // ... even back where it landed
    EXPECT_EQ(h.advance(2000), "");
    EXPECT_EQ(h.up(2100), "");  // nor a tap (too long)
    EXPECT_EQ(h.all(), "");
  }
}

TEST(Gestures, EventsFireDueTimersFirst) {
  {
    Harness h;  // a lift exactly at hold_ms: the hold came first
    h.down(0);
    EXPECT_EQ(h.up(500), "HoldGrow@500x1 Release@500");
  }
  {
    Harness h;  // a lift just before: nothing (past tap_ms, short of hold_ms)
    h.down(0);
    EXPECT_EQ(h.up(499), "");
  }
  {
    Harness h;  // a move past pan_mm after the timer was due, without advance()
    h.down(0);
    EXPECT_EQ(h.move(650, 5.0f), "HoldGrow@600x2 Grab@650 Drag@650");
  }
  {
    Harness h;  // the fullest call: hold, move past pan_mm and lift in one event
    h.down(0);
    EXPECT_EQ(h.up(520, 6.0f), "HoldGrow@500x1 Grab@520 Drag@520 Release@520");
  }
}

TEST(Gestures, LongPressThenDrag) {
  Harness h;
  h.down(0);
  EXPECT_EQ(h.advance(600), "HoldGrow@600x2");
  EXPECT_EQ(h.move(650, 3.0f), "");  // past hold_mm, within pan_mm: the grip stops growing
  EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
  EXPECT_EQ(h.advance(1000), "");
  EXPECT_EQ(h.move(1010, 4.1f), "Grab@1010 Drag@1010");
  EXPECT_EQ(h.move(1020, 8.0f), "Drag@1020");
  EXPECT_EQ(h.advance(2000), "");
  EXPECT_EQ(h.up(2010, 8.0f), "Release@2010");
}

TEST(Gestures, LongPressLiftAfterSmallMoveIsARelease) {
  Harness h;
  h.down(0);
  h.advance(500);
  h.move(600, 3.0f);
  EXPECT_EQ(h.up(700, 3.0f), "Release@700");
}

TEST(Gestures, GrowthLimit) {
  Harness h;
  h.down(0);
  EXPECT_EQ(h.advance(500), "HoldGrow@500x1");
  h.g.limitGrowth(3);
  EXPECT_EQ(h.advance(10000), "HoldGrow@700x3");
  EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);  // a resting finger wakes nobody
  EXPECT_EQ(h.advance(20000), "");
  EXPECT_EQ(h.up(20001), "Release@20001");
  // The limit was that primary's: the next one grows past it.
  h.down(30000);
  EXPECT_EQ(h.advance(30900), "HoldGrow@30900x5");
}

TEST(Gestures, GrowthLimitOfOneStopsAtOnce) {
  Harness h;
  h.down(0);
  h.advance(500);
  h.g.limitGrowth(1);
  EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
  EXPECT_EQ(h.advance(5000), "");
}

// ---------------------------------------------------------------- second finger

// The primary drags from 0 to 37.5 mm over 300 ms.
void primaryDrag(Harness& h, double t) {
  h.down(t);
  for (int k = 1; k <= 15; ++k) h.move(t + 20 * k, 2.5f * float(k));
}

TEST(Gestures, SecondFingerSwipeLeavesThePrimaryAlone) {
  Harness alone, two;
  primaryDrag(alone, 0);
  alone.up(400, 37.5f);

  two.down(0);
  for (int k = 1; k <= 15; ++k) {
    two.move(20 * k, 2.5f * float(k));
    // The second finger (slot 3) lands at 110 ms, then moves 1.5 mm each 20 ms.
    if (k == 5) {
      EXPECT_EQ(two.down(110, -20.0f, 10.0f, 3), "");
    }
    if (k >= 6) {
      const std::string got = two.move(20 * k + 5, -20.0f - 1.5f * float(k - 5), 10.0f, 3);
      // 10.5 mm at k = 12 (245 ms, 135 ms after landing): one Swipe.
      EXPECT_EQ(got, k == 12 ? "Swipe@245" : "") << k;
    }
  }
  EXPECT_TRUE(two.g.primaryActive());
  EXPECT_EQ(two.up(380, 0.0f, 0.0f, 3), "");
  two.up(400, 37.5f);

  std::vector<Intent> primary;
  const Intent* swipe = nullptr;
  for (const Intent& i : two.log)
    if (i.kind == IntentKind::Swipe) {
      swipe = &i;
    } else {
      primary.push_back(i);
    }
  ASSERT_NE(swipe, nullptr);
  EXPECT_FLOAT_EQ(swipe->x0, two.nx(-20.0f));
  EXPECT_FLOAT_EQ(swipe->y0, two.ny(10.0f));
  EXPECT_FLOAT_EQ(swipe->x, two.nx(-20.0f - 1.5f * 7));
  // The primary's stream is exactly what it is without the second finger.
  EXPECT_EQ(Harness::describe(primary), alone.all());
  ASSERT_EQ(primary.size(), alone.log.size());
  for (std::size_t k = 0; k < primary.size(); ++k) {
    EXPECT_EQ(primary[k].x, alone.log[k].x);
    EXPECT_EQ(primary[k].y, alone.log[k].y);
  }
  EXPECT_EQ(alone.all(),
            "Grab@40 Drag@40 Drag@60 Drag@80 Drag@100 Drag@120 Drag@140 Drag@160 Drag@180 "
            "Drag@200 Drag@220 Drag@240 Drag@260 Drag@280 Drag@300 Release@400");
}

TEST(Gestures, SwipeDistanceAndTime) {
  auto run = [](float mm, double after_ms) {
    Harness h;
    h.down(0);
    h.move(10, 5.0f);  // primary grabbed
    h.down(100, 30.0f, 0.0f, 1);
    const std::string got = h.move(100 + after_ms, 30.0f, mm, 1);
    if (!got.empty()) {  // at most one per contact
      EXPECT_EQ(h.move(100 + after_ms + 10, 30.0f, mm + 20.0f, 1), "");
    }
    return got;
  };
  EXPECT_EQ(run(10.1f, 300), "Swipe@400");
  EXPECT_EQ(run(9.9f, 300), "");   // too short
  EXPECT_EQ(run(10.1f, 500), "Swipe@600");  // inclusive
  EXPECT_EQ(run(10.1f, 501), "");  // too slow
  EXPECT_EQ(run(-10.1f, 300), "Swipe@400");  // any direction: the reader reads it
}

TEST(Gestures, SwipeTooSlowThenFastIsStillTooSlow) {
  Harness h;
  h.down(0);
  h.move(5, 5.0f);
  h.down(10, 20.0f, 0.0f, 1);
  EXPECT_EQ(h.move(300, 25.0f, 0.0f, 1), "");
  EXPECT_EQ(h.move(600, 40.0f, 0.0f, 1), "");  // 20 mm, but 590 ms after landing
  EXPECT_EQ(h.all(), "Grab@5 Drag@5");
}

TEST(Gestures, SecondFingerNeverGrabsNorChangesATap) {
  Harness h;
  h.down(0);
  h.down(20, 20.0f, 0.0f, 1);
  EXPECT_EQ(h.move(60, 35.0f, 0.0f, 1), "Swipe@60");
  EXPECT_EQ(h.move(80, 50.0f, 0.0f, 1), "");
  EXPECT_FALSE(h.g.primaryActive());
  EXPECT_EQ(h.up(100, 0.0f, 0.0f, 1), "");
  EXPECT_EQ(h.up(150), "Tap@150");  // the primary still taps
}

TEST(Gestures, SecondFingerDuringLongPress) {
  Harness h;
  h.down(0);
  h.advance(500);
  h.down(550, 20.0f, 0.0f, 1);
  EXPECT_EQ(h.move(600, 20.0f, 12.0f, 1), "HoldGrow@600x2 Swipe@600");
  EXPECT_EQ(h.advance(700), "HoldGrow@700x3");  // the hold goes on
  h.up(710, 20.0f, 12.0f, 1);
  EXPECT_EQ(h.up(720), "Release@720");
}

TEST(Gestures, OneSwipePerContactButEachNewSecondFingerSwipes) {
  Harness h;
  h.down(0);
  h.move(10, 5.0f);
  for (int k = 0; k < 5; ++k) {
    const double t = 100 + 200 * k;
    h.down(t, 30.0f, 0.0f, 1 + k % 2);  // alternating slots
    EXPECT_EQ(h.move(t + 100, 30.0f, 15.0f, 1 + k % 2), "Swipe@" + std::to_string(int(t + 100)));
    h.up(t + 150, 30.0f, 15.0f, 1 + k % 2);
  }
  EXPECT_EQ(h.up(2000, 5.0f), "Release@2000");
  int swipes = 0;
  for (const Intent& i : h.log) swipes += i.kind == IntentKind::Swipe;
  EXPECT_EQ(swipes, 5);
}

TEST(Gestures, ThirdFingerIgnored) {
  Harness h;
  h.down(0);
  h.move(10, 5.0f);
  h.down(100, 30.0f, 0.0f, 1);
  EXPECT_EQ(h.down(110, -30.0f, 0.0f, 2), "");
  EXPECT_EQ(h.move(150, -30.0f, 20.0f, 2), "");  // the third finger swipes: nothing
  EXPECT_EQ(h.up(160, 30.0f, 0.0f, 1), "");       // the second lifts, the third stays
  EXPECT_EQ(h.move(170, -30.0f, 40.0f, 2), "");   // still the third: nothing
  EXPECT_EQ(h.down(180, 30.0f, 0.0f, 4), "");     // two down already (primary + third)
  EXPECT_EQ(h.move(200, 30.0f, 20.0f, 4), "");
  EXPECT_EQ(h.move(210, 6.0f), "Drag@210");        // the primary is untouched
  h.up(220, -30.0f, 40.0f, 2);
  h.up(230, 30.0f, 20.0f, 4);
  // Now only the primary is down: a new contact is a second finger again.
  h.down(300, 30.0f, 0.0f, 5);
  EXPECT_EQ(h.move(350, 30.0f, 20.0f, 5), "Swipe@350");
  EXPECT_EQ(h.g.contacts(), 5);  // every accepted Down, the ignored ones too
}

TEST(Gestures, PrimaryLiftedFirst) {
  Harness h;
  h.down(0);
  h.move(10, 5.0f);
  h.down(100, 30.0f, 0.0f, 1);
  EXPECT_EQ(h.up(150, 5.0f), "Release@150");
  EXPECT_TRUE(h.g.anyContact());
  EXPECT_EQ(h.move(200, 30.0f, 20.0f, 1), "");  // the second finger swipes: ignored
  EXPECT_EQ(h.down(250, 0.0f, 0.0f, 0), "");     // a new finger while one is down: ignored
  EXPECT_EQ(h.move(300, 20.0f, 0.0f, 0), "");    // it never grabs
  EXPECT_EQ(h.up(350, 20.0f, 0.0f, 0), "");
  EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
  EXPECT_EQ(h.advance(2000), "");                // nor long-presses
  EXPECT_EQ(h.up(2100, 30.0f, 20.0f, 1), "");
  EXPECT_FALSE(h.g.anyContact());
  // All up: the next contact is a primary.
  h.down(3000);
  EXPECT_EQ(h.up(3100), "Tap@3100");
  EXPECT_EQ(h.all(), "Grab@10 Drag@10 Release@150 Tap@3100");
}

TEST(Gestures, PendingPrimaryLiftedFirstTapsAndTheRestIsIgnored) {
  Harness h;
  h.down(0);
  h.down(50, 30.0f, 0.0f, 1);
  EXPECT_EQ(h.up(100), "Tap@100");
  EXPECT_EQ(h.move(150, 30.0f, 20.0f, 1), "");
}

// ---------------------------------------------------------------- cancel

TEST(Gestures, CancelAfterGrab) {
  Harness h;
  h.down(0);
  h.move(10, 5.0f);
  EXPECT_EQ(h.cancel(20), "Cancel@20");
  EXPECT_FALSE(h.g.anyContact());
  EXPECT_FALSE(h.g.primaryActive());
  EXPECT_EQ(h.up(30, 5.0f), "");  // its lift, if it comes, is for a slot not down
  EXPECT_FLOAT_EQ(h.log.back().x, h.nx(5.0f));
  EXPECT_EQ(h.all(), "Grab@10 Drag@10 Cancel@20");
}

TEST(Gestures, CancelAfterHoldAndWhilePending) {
  {
    Harness h;
    h.down(0);
    h.advance(500);
    EXPECT_EQ(h.cancel(550), "Cancel@550");
  }
  {
    Harness h;  // a pending contact cancelled: no tap
    h.down(0);
    EXPECT_EQ(h.cancel(50), "");
    EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
    EXPECT_EQ(h.advance(1000), "");
  }
  {
    Harness h;  // every contact cancelled (an unplug): the primary cancels, the rest is quiet
    h.down(0);
    h.move(10, 5.0f);
    h.down(20, 30.0f, 0.0f, 1);
    EXPECT_EQ(h.cancel(30, 1), "");
    EXPECT_EQ(h.cancel(30, 0), "Cancel@30");
    EXPECT_FALSE(h.g.anyContact());
  }
}

TEST(Gestures, DownOnABusySlotCancelsTheOldContact) {
  Harness h;
  h.down(0);
  h.move(10, 5.0f);
  EXPECT_EQ(h.down(20, 20.0f), "Cancel@20");  // a missed lift
  EXPECT_EQ(h.move(40, 25.0f), "Grab@40 Drag@40");  // the new contact is the primary
  EXPECT_EQ(h.g.contacts(), 2);
}

// ---------------------------------------------------------------- keys

TEST(Gestures, PageKeys) {
  Harness h;
  EXPECT_EQ(h.key(0, true), "PageForward@0");
  EXPECT_EQ(h.key(10, false), "PageBack@10");
  h.down(20);
  h.move(30, 5.0f);
  EXPECT_EQ(h.key(40, true), "PageForward@40");  // whatever the contacts do
  EXPECT_EQ(h.move(50, 6.0f), "Drag@50");
  EXPECT_EQ(h.g.contacts(), 1);
}

TEST(Gestures, PageKeyFiresDueTimers) {
  Harness h;
  h.down(0);
  EXPECT_EQ(h.key(500, true), "HoldGrow@500x1 PageForward@500");
}

// ---------------------------------------------------------------- bad events

TEST(Gestures, NonFiniteAndOutOfRangeDownsAreDropped) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::pair<float, float> bad[] = {{nan, 0.5f},   {0.5f, nan},    {inf, 0.5f},    {0.5f, -inf},
                                         {1.01f, 0.5f}, {-0.01f, 0.5f}, {0.5f, 1.0001f}};
  for (auto [x, y] : bad) {
    Harness h;
    EXPECT_EQ(h.raw(TouchKind::Down, 0, 0, x, y), "");
    EXPECT_FALSE(h.g.anyContact());
    EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
    EXPECT_EQ(h.raw(TouchKind::Move, 10, 0, 0.9f, 0.9f), "");  // no contact to move
    EXPECT_EQ(h.raw(TouchKind::Up, 20, 0, 0.9f, 0.9f), "");
    EXPECT_EQ(h.advance(1000), "");
    EXPECT_EQ(h.g.contacts(), 0);
  }
}

TEST(Gestures, EdgesOfTheScreenAreInRange) {
  Harness h;
  EXPECT_EQ(h.raw(TouchKind::Down, 0, 0, 0.0f, 1.0f), "");
  EXPECT_EQ(h.raw(TouchKind::Up, 50, 0, 0.0f, 1.0f), "Tap@50");
  EXPECT_EQ(h.raw(TouchKind::Down, 1000, 0, 1.0f, 0.0f), "");
  EXPECT_EQ(h.raw(TouchKind::Up, 1050, 0, 1.0f, 0.0f), "Tap@1050");
}

TEST(Gestures, BadMovesAreDroppedAndBadLiftsStillLift) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  Harness h;
  h.down(0);
  h.move(10, 5.0f);
  EXPECT_EQ(h.raw(TouchKind::Move, 20, 0, nan, 0.5f), "");
  EXPECT_EQ(h.raw(TouchKind::Move, 30, 0, 0.5f, inf), "");
  EXPECT_EQ(h.raw(TouchKind::Move, 40, 0, 1.5f, 0.5f), "");
  EXPECT_EQ(h.raw(TouchKind::Up, 50, 0, nan, nan), "Release@50");
  EXPECT_FLOAT_EQ(h.log.back().x, h.nx(5.0f));  // at its last good position
  EXPECT_FALSE(h.g.anyContact());
  // A pending contact lifted with a bad position still taps.
  h.down(1000);
  EXPECT_EQ(h.raw(TouchKind::Up, 1050, 0, inf, 0.5f), "Tap@1050");
}

TEST(Gestures, DroppedEventsDoNotMoveTime) {
  Harness h;
  h.down(0);
  h.raw(TouchKind::Move, 900, 0, std::numeric_limits<float>::quiet_NaN(), 0.5f);  // dropped
  h.raw(TouchKind::Move, 900, 11, 0.5f, 0.5f);                                    // dropped
  EXPECT_EQ(h.up(100), "Tap@100");
}

TEST(Gestures, OutOfRangeSlots) {
  Harness h;
  for (int slot : {-1, kTouchSlots, 1000, std::numeric_limits<int>::min()}) {
    EXPECT_EQ(h.raw(TouchKind::Down, 0, slot, 0.5f, 0.5f), "") << slot;
    EXPECT_EQ(h.raw(TouchKind::Move, 10, slot, 0.9f, 0.5f), "") << slot;
    EXPECT_EQ(h.raw(TouchKind::Up, 20, slot, 0.9f, 0.5f), "") << slot;
    EXPECT_EQ(h.raw(TouchKind::Cancel, 20, slot, 0.9f, 0.5f), "") << slot;
  }
  EXPECT_FALSE(h.g.anyContact());
  EXPECT_EQ(h.g.contacts(), 0);
  // The last slot works.
  EXPECT_EQ(h.down(100, 0.0f, 0.0f, kTouchSlots - 1), "");
  EXPECT_EQ(h.move(110, 5.0f, 0.0f, kTouchSlots - 1), "Grab@110 Drag@110");
  // A stray slot in the middle of a drag leaves it alone.
  EXPECT_EQ(h.raw(TouchKind::Up, 120, kTouchSlots, 0.5f, 0.5f), "");
  EXPECT_TRUE(h.g.primaryActive());
}

TEST(Gestures, MovesAndLiftsOfSlotsNotDownAreIgnored) {
  Harness h;
  EXPECT_EQ(h.move(0, 10.0f, 0.0f, 2), "");
  EXPECT_EQ(h.up(10, 10.0f, 0.0f, 2), "");
  EXPECT_EQ(h.cancel(20, 2), "");
  EXPECT_FALSE(h.g.anyContact());
}

// ---------------------------------------------------------------- time

TEST(Gestures, TimeGoingBackwardsIsClamped) {
  Harness h;
  h.down(1000);
  // A lift stamped earlier than the landing counts as at the landing: a 0 ms tap.
  EXPECT_EQ(h.up(900), "Tap@1000");
  // After advance(), events earlier than it count as then.
  h.down(5000);
  EXPECT_EQ(h.advance(5300), "");
  EXPECT_EQ(h.up(5100), "Tap@5300");
  h.down(10000);
  EXPECT_EQ(h.advance(10600), "HoldGrow@10600x2");
  EXPECT_EQ(h.move(10200, 5.0f), "Grab@10600 Drag@10600");
  EXPECT_EQ(h.advance(10000), "");  // advancing into the past does nothing
  EXPECT_EQ(h.move(10300, 6.0f), "Drag@10600");
}

TEST(Gestures, NonFiniteTimeIsTheLastTime) {
  Harness h;
  h.down(100);
  EXPECT_EQ(h.move(std::numeric_limits<double>::quiet_NaN(), 5.0f), "Grab@100 Drag@100");
  EXPECT_EQ(h.move(std::numeric_limits<double>::infinity(), 6.0f), "Drag@100");
  EXPECT_EQ(h.advance(std::numeric_limits<double>::infinity()), "");
  EXPECT_EQ(h.up(200, 6.0f), "Release@200");
}

// ---------------------------------------------------------------- screens

// One session, in millimetres: a tap, a bounce, a drag just under and past pan_mm, a long press
// with a second finger's swipe, a swipe too short.
void session(Harness& h) {
  h.down(0, -40.0f, 10.0f);
  h.up(100, -38.0f, 11.5f);           // 2.5 mm: tap
  h.down(200, -36.0f, 12.0f);          // bounce
  h.up(250, -36.0f, 12.0f);
  h.down(1000, 10.0f, -10.0f);
  h.move(1020, 10.0f + 2.2f, -10.0f + 2.9f);  // 3.64 mm: pending
  h.move(1040, 10.0f + 2.4f, -10.0f + 3.4f);  // 4.16 mm: grab
  h.move(1060, 30.0f, 0.0f);
  h.up(1080, 30.0f, 0.0f);
  h.down(2000, 0.0f, 30.0f);
  h.move(2300, 1.5f, 31.2f);           // 1.92 mm: still a hold
  h.advance(2650);
  h.down(2700, 40.0f, 30.0f, 1);
  h.move(2800, 40.0f - 6.0f, 30.0f + 7.9f, 1);  // 9.92 mm: no swipe yet
  h.move(2850, 40.0f - 6.0f, 30.0f + 8.2f, 1);  // 10.16 mm: swipe
  h.up(2900, 34.0f, 38.2f, 1);
  h.down(2950, 40.0f, 30.0f, 2);
  h.move(3000, 40.0f + 7.0f, 30.0f - 7.0f, 2);  // 9.9 mm: too short
  h.up(3050, 47.0f, 23.0f, 2);
  h.advance(3110);
  h.up(3200, 1.5f, 31.2f);
}

TEST(Gestures, SamePhysicalMotionOnBothOrientations) {
  GestureOptions landscape, portrait;
  landscape.screen_width_px = 1872;
  landscape.screen_height_px = 1404;
  portrait.screen_width_px = 1404;
  portrait.screen_height_px = 1872;
  Harness a(landscape), b(portrait);
  session(a);
  session(b);
  // Timers fire before each event: the hold grows at every event of the second fingers too.
  const std::string expected =
      "Tap@100 Grab@1040 Drag@1040 Drag@1060 Release@1080 HoldGrow@2600x2 HoldGrow@2700x3 "
      "HoldGrow@2800x4 Swipe@2850 HoldGrow@2900x5 HoldGrow@3000x6 HoldGrow@3100x7 HoldGrow@3200x8 "
      "Release@3200";
  EXPECT_EQ(a.all(), expected);
  EXPECT_EQ(b.all(), expected);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t k = 0; k < a.log.size(); ++k) {  // the same places, in millimetres
    EXPECT_NEAR(a.mmX(a.log[k].x), b.mmX(b.log[k].x), 1e-3f) << k;
    EXPECT_NEAR(a.mmY(a.log[k].y), b.mmY(b.log[k].y), 1e-3f) << k;
    if (a.log[k].kind != IntentKind::Swipe) continue;
    EXPECT_NEAR(a.mmX(a.log[k].x0), b.mmX(b.log[k].x0), 1e-3f) << k;
    EXPECT_NEAR(a.mmY(a.log[k].y0), b.mmY(b.log[k].y0), 1e-3f) << k;
  }
}

TEST(Gestures, DensityScalesTheThresholds) {
  // The same normalized motion is half the millimetres at twice the density.
  GestureOptions o;
  Harness at300(o);
  o.dpi = 600.0f;
  Harness at600(o);
  const float x = at300.nx(5.0f);  // 5 mm at 300 dpi, 2.5 mm at 600 dpi
  for (Harness* h : {&at300, &at600}) {
    h->raw(TouchKind::Down, 0, 0, 0.5f, 0.5f);
    h->raw(TouchKind::Up, 100, 0, x, 0.5f);
  }
  EXPECT_EQ(at300.all(), "Grab@100 Drag@100 Release@100");
  EXPECT_EQ(at600.all(), "Tap@100");
}

// ---------------------------------------------------------------- state and allocation

TEST(Gestures, StateQueries) {
  Harness h;
  EXPECT_FALSE(h.g.anyContact());
  EXPECT_FALSE(h.g.primaryActive());
  EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
  h.down(0);
  EXPECT_TRUE(h.g.anyContact());
  EXPECT_FALSE(h.g.primaryActive());
  EXPECT_EQ(h.g.nextDeadlineMs(), 500.0);
  h.move(10, 5.0f);
  EXPECT_TRUE(h.g.primaryActive());
  EXPECT_EQ(h.g.nextDeadlineMs(), -1.0);
  h.up(20, 5.0f);
  EXPECT_FALSE(h.g.anyContact());
  EXPECT_EQ(h.g.contacts(), 1);
}

TEST(Gestures, FeedingAllocatesNothing) {
  GestureRecognizer g;
  Intent out[GestureRecognizer::kMaxIntentsPerCall];
  int intents = 0;
  const long before = test::allocationCount();
  for (int k = 0; k < 2000; ++k) {
    const double t = 1000.0 * k;
    const float x = 0.2f + 0.0003f * float(k % 1000);
    intents += g.feed({t, TouchKind::Down, k % kTouchSlots, x, 0.5f}, out);
    intents += g.advance(t + 700, out);
    intents += g.feed({t + 710, TouchKind::Down, (k + 1) % kTouchSlots, x, 0.8f}, out);
    intents += g.feed({t + 750, TouchKind::Move, (k + 1) % kTouchSlots, x + 0.1f, 0.8f}, out);
    intents += g.feed({t + 790, TouchKind::Move, k % kTouchSlots, x + 0.05f, 0.5f}, out);
    intents += g.feed({t + 810, TouchKind::KeyForward, 0, 0.0f, 0.0f}, out);
    intents += g.feed({t + 850, TouchKind::Up, (k + 1) % kTouchSlots, x + 0.1f, 0.8f}, out);
    intents += g.feed({t + 900, TouchKind::Up, k % kTouchSlots, x + 0.05f, 0.5f}, out);
  }
  EXPECT_EQ(test::allocationCount() - before, 0);
  // HoldGrow, Swipe, Grab, Drag, PageForward, Release each round.
  EXPECT_EQ(intents, 2000 * 6);
  EXPECT_EQ(g.contacts(), 4000);
}

}  // namespace
}  // namespace folio::input
