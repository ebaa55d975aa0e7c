// The reader between touch and simulation, on the sample book: drags, taps, bounces, page keys,
// finger bookmarking, stack grab, cancel, latency, when the position is saved, no allocation.
// Leaf counts are the simulation's own (what a person sees), not the reader's bookkeeping alone.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "book/book_file.h"
#include "input/gesture_driver.h"
#include "input/gesture_script.h"
#include "reader/reader.h"
#include "sim/simulation.h"
#include "support/alloc_counter.h"

namespace folio::reader {
namespace {

using input::TouchEvent;
using input::TouchKind;

constexpr int kW = 1872, kH = 1404;  // the screen the events are normalized to (300 dpi)

// Touch events written as gestures (times in ms).
struct Script {
  std::vector<TouchEvent> ev;
  void at(double t, TouchKind k, int slot, double x, double y) {
    ev.push_back({t, k, slot, float(x), float(y)});
  }
  // A straight drag of `slot` from (x0, y0) to (x1, y1) in `ms`, events every 16 ms.
  void drag(double t0, int slot, double x0, double y0, double x1, double y1, double ms, bool lift = true) {
    at(t0, TouchKind::Down, slot, x0, y0);
    const int n = std::max(1, int(ms / 16));
    for (int k = 1; k <= n; ++k) {
      const double s = double(k) / n;
      at(t0 + s * ms, TouchKind::Move, slot, x0 + s * (x1 - x0), y0 + s * (y1 - y0));
    }
    if (lift) at(t0 + ms + 16, TouchKind::Up, slot, x1, y1);
  }
  void tap(double t, double x, double y) {
    at(t, TouchKind::Down, 0, x, y);
    at(t + 80, TouchKind::Up, 0, x, y);
  }
  void key(double t, TouchKind k) { at(t, k, 0, 0, 0); }
  double end() const { return ev.empty() ? 0.0 : ev.back().t_ms; }
};

struct Session {
  std::unique_ptr<sim::Simulation> sim;
  view::Camera camera;  // the one on screen
  // Called after every frame (the page-on-screen tests look at the page in hand there).
  std::function<void(double t)> after_frame;
  std::unique_ptr<Reader> reader;
  int left_before = 0;
  std::vector<int> saved;  // positions handed out to be saved, in order
  long frames = 0;
  bool saved_while_moving = false;
  std::vector<double> speeds;  // the page's fastest node after each frame (m/s)
  std::vector<double> edge_x;  // X of the fore-edge's middle node after each frame (m)
  // The travelling leaf after each frame: what the reader says, the time, and the height of its
  // fore-edge's middle node and of the page's (m; 0 without one).
  std::vector<TransitInfo> transits;
  std::vector<double> times, transit_edge_y, page_edge_y;

  // The flat spread's camera on a kW x kH screen: the one the drags below are written for
  // (kRightX, kLeftX).
  Session() { init(nullptr, kW, kH); }
  // The events are normalized to a w x h screen showing `view`.
  Session(view::CameraView view, int w, int h) { init(&view, w, h); }
  // mirrored: the camera of a right-to-left book (the flat spread's, mirrored).
  explicit Session(bool mirrored) { init(nullptr, kW, kH, mirrored); }
  void init(const view::CameraView* view, int w, int h, bool mirrored = false) {
    sim = sim::createSimulation(book::loadSceneFile(std::string(FOLIO_SOURCE_DIR) + "/assets/sample/book.ini"));
    camera = view ? input::GestureDriver::camera(*sim, *view, float(w) / float(h))
                  : input::GestureDriver::flatSpreadCamera(*sim, float(w) / float(h));
    camera.setMirrored(mirrored);
    ReaderOptions o;
    o.gestures.screen_width_px = w;
    o.gestures.screen_height_px = h;
    reader = std::make_unique<Reader>(*sim, camera, o);
    left_before = sim->leftLeaves();
    saved.reserve(64);
    speeds.reserve(8192);
    edge_x.reserve(8192);
    transits.reserve(8192);
    times.reserve(8192);
    transit_edge_y.reserve(8192);
    page_edge_y.reserve(8192);
  }
  // Frames at 60 Hz with the events due by each, until the events are done and the reader is
  // no longer busy (at most max_s after the last event).
  void run(const Script& s, double max_s = 12.0, bool to_rest = true) {
    const double dt = sim->params().dt * 1e3;
    std::size_t next = 0;
    for (long f = 0; f < long((s.end() + max_s * 1e3) / dt); ++f) {
      const double t = double(f) * dt;
      const std::size_t first = next;
      while (next < s.ev.size() && s.ev[next].t_ms <= t) ++next;
      reader->input(s.ev.data() + first, int(next - first));
      speeds.push_back(reader->frame(t).page_speed);
      edge_x.push_back(sim->hasActivePage() ? sim->pageNode(sim->gridX(), sim->gridY() / 2).x() : 0.0);
      const int edge = sim->gridX() * (sim->gridY() + 1) + sim->gridY() / 2;
      transits.push_back(reader->transit());
      times.push_back(t);
      transit_edge_y.push_back(reader->transitLeaf().active ? reader->transitLeaf().nodes[std::size_t(edge)].y() : 0.0);
      page_edge_y.push_back(sim->hasActivePage() ? sim->pageNode(sim->gridX(), sim->gridY() / 2).y() : 0.0);
      ++frames;
      if (after_frame) after_frame(t);
      int leaves = 0;
      if (reader->takePositionToSave(leaves)) {
        saved.push_back(leaves);
        saved_while_moving |= sim->hasActivePage();
      }
      if (next == s.ev.size() && t >= s.end() && !reader->busy()) return;
    }
    if (to_rest) ADD_FAILURE() << "the book did not come to rest";
  }
  int left() const { return sim->leftLeaves(); }
};

// The right page's fore-edge area and the left page's, at mid height, on the default camera.
constexpr double kRightX = 0.85, kLeftX = 0.15, kMidY = 0.5;

// A flick: the finger crosses a third of the screen in 120 ms and lifts while moving. The page
// lags such a hand (one implicit step a frame), so let go at once it falls back onto its block;
// the driver's follow-through (input::GestureDriver::lift) carries it over. A drag as far but
// slow, let go before the binding, falls back, and so does a flick that stopped before it lifted.
TEST(Reader, FlickTurnsOneLeafEachWay) {
  Session s;
  Script g;
  g.drag(0, 0, kRightX, kMidY, 0.52, kMidY, 120);
  g.drag(3000, 0, kLeftX, kMidY, 0.48, kMidY, 120);
  g.drag(6000, 0, kRightX, kMidY, 0.52, kMidY, 1500);
  // A flick that stops and holds the page 200 ms before it lifts is a drag let go, too.
  g.drag(9000, 0, kRightX, kMidY, 0.52, kMidY, 120, false);
  g.at(9320, TouchKind::Up, 0, 0.52, kMidY);
  s.run(g);
  EXPECT_EQ(s.reader->stats().turns_forward, 1);
  EXPECT_EQ(s.reader->stats().turns_back, 1);
  EXPECT_EQ(s.left(), s.left_before);
  EXPECT_EQ(s.reader->stats().contacts, 4);
}

TEST(Reader, DragsTurnThreeForwardAndOneBack) {
  Session s;
  Script g;
  double t = 0;
  for (int k = 0; k < 3; ++k, t += 2500) g.drag(t, 0, kRightX, kMidY, kLeftX, kMidY, 800);
  g.drag(t, 0, kLeftX, kMidY, kRightX, kMidY, 800);
  s.run(g);
  EXPECT_EQ(s.left(), s.left_before + 2);
  EXPECT_EQ(s.reader->stats().turns_forward, 3);
  EXPECT_EQ(s.reader->stats().turns_back, 1);
  EXPECT_EQ(s.reader->stats().grip_max, 1);
  EXPECT_EQ(s.reader->stats().contacts, 4);
  // Saved at rest after each turn, never while a page moved.
  ASSERT_FALSE(s.saved.empty());
  EXPECT_EQ(s.saved.back(), s.left());
  EXPECT_FALSE(s.saved_while_moving);
  EXPECT_EQ(s.saved, (std::vector<int>{s.left_before + 1, s.left_before + 2, s.left_before + 3, s.left_before + 2}));
}

// A device that stalls a frame (the first lift's shader build, a lost stretch of the touch
// stream) hands the reader a drag across the book as one jump: down at the fore-edge, one move
// to the far page, held there. The hand carries the page over the tent rather than yanking the
// grabbed node straight at the far page, where it folds into the binding and falls back (the
// system test's first drag on the emulated device; on the spread camera 15 of 27 such jumps did
// not turn before GestureDriver::setLead).
TEST(Reader, JumpAcrossTheBookTurnsALeaf) {
  struct Case {
    const char* camera;
    std::optional<view::CameraView> view;
    double from_x, y, to_x, after_ms;
  };
  const Case cases[] = {{"flat spread", std::nullopt, 0.85, 0.40, 0.20, 50},
                        {"spread", view::CameraView::Spread, 0.85, 0.50, 0.15, 50},
                        {"spread", view::CameraView::Spread, 0.80, 0.40, 0.10, 17}};
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << c.camera << " camera, " << c.from_x << " -> " << c.to_x
                                      << " at y " << c.y << " after " << c.after_ms << " ms");
    Session s = c.view ? Session(*c.view, kW, kH) : Session();
    Script g;
    g.at(0, TouchKind::Down, 0, c.from_x, c.y);
    g.at(c.after_ms, TouchKind::Move, 0, c.to_x, c.y);
    g.at(3000, TouchKind::Up, 0, c.to_x, c.y);
    s.run(g);
    EXPECT_EQ(s.reader->stats().contacts, 1);
    EXPECT_EQ(s.reader->stats().turns_forward, 1);
    EXPECT_EQ(s.left(), s.left_before + 1);
  }
}

TEST(Reader, TapsTurnForwardAndBack) {
  Session s;
  Script g;
  g.tap(0, 0.9, kMidY);
  g.tap(3000, 0.1, kMidY);
  g.tap(6000, 0.1, kMidY);
  g.tap(9000, 0.5, kMidY);  // the middle third does nothing
  s.run(g);
  EXPECT_EQ(s.reader->stats().turns_forward, 1);
  EXPECT_EQ(s.reader->stats().turns_back, 2);
  EXPECT_EQ(s.left(), s.left_before - 1);
}

TEST(Reader, BouncingDoubleTapTurnsOneLeaf) {
  Session s;
  Script g;
  g.tap(0, 0.9, kMidY);
  g.tap(80 + 100, 0.9, kMidY);  // lands 100 ms after the first lift, same place: a bounce
  s.run(g);
  EXPECT_EQ(s.reader->stats().turns_forward, 1);
  EXPECT_EQ(s.left(), s.left_before + 1);
}

TEST(Reader, QuickSecondTapTurnsTwoLeaves) {
  // Not a bounce (300 ms later): the second turn waits for the first page to land.
  Session s;
  Script g;
  g.tap(0, 0.9, kMidY);
  g.tap(380, 0.9, kMidY);
  s.run(g);
  EXPECT_EQ(s.reader->stats().turns_forward, 2);
  EXPECT_EQ(s.left(), s.left_before + 2);
}

TEST(Reader, PeekAndPutBackChangesNothing) {
  Session s;
  Script g;
  g.drag(0, 0, kRightX, kMidY, 0.62, 0.45, 500);
  s.run(g);
  EXPECT_EQ(s.left(), s.left_before);
  EXPECT_EQ(s.reader->stats().turns_forward + s.reader->stats().turns_back, 0);
  EXPECT_TRUE(s.saved.empty());  // nothing changed: nothing to save
}

TEST(Reader, PageKeysTurnLikeTaps) {
  Session s;
  Script g;
  g.key(0, TouchKind::KeyForward);
  g.key(2500, TouchKind::KeyForward);
  g.key(5000, TouchKind::KeyBack);
  s.run(g);
  EXPECT_EQ(s.reader->stats().turns_forward, 2);
  EXPECT_EQ(s.reader->stats().turns_back, 1);
  EXPECT_EQ(s.left(), s.left_before + 1);
}

// A right-to-left book (a mirrored camera): the same script does the opposite. A drag from the
// left page's fore-edge to the right and a tap on the left third turn forward there, a tap on
// the right third back; the leaf counts are in reading order (forward: the left block grows).
TEST(Reader, RightToLeftMirrorsDragsAndTapZones) {
  Script g;
  g.drag(0, 0, kLeftX, kMidY, kRightX, kMidY, 800);
  g.tap(2500, 0.1, kMidY);
  g.tap(5500, 0.9, kMidY);
  for (const bool rtl : {false, true}) {
    SCOPED_TRACE(rtl ? "rtl" : "ltr");
    Session s(rtl);
    s.run(g);
    EXPECT_EQ(s.reader->stats().turns_forward, rtl ? 2 : 1);
    EXPECT_EQ(s.reader->stats().turns_back, rtl ? 1 : 2);
    EXPECT_EQ(s.left(), s.left_before + (rtl ? 1 : -1));
    // Turn by turn (the order tells each gesture's direction): saved at rest after each.
    const int b = s.left_before, d = rtl ? 1 : -1;
    EXPECT_EQ(s.saved, (std::vector<int>{b + d, b + 2 * d, b + d}));
  }
}

// Finger bookmarking: finger 0 lifts the right page and holds it; finger 1 swipes toward the
// binding (from the left page's area toward the middle of the screen) `toward` times and away
// `away` times; then finger 0 carries the grip over the binding.
void bookmark(Session& s, int toward, int away) {
  Script g;
  g.drag(0, 0, kRightX, kMidY, 0.72, 0.45, 300, false);
  double t = 600;
  for (int k = 0; k < toward; ++k, t += 400) g.drag(t, 1, 0.20, 0.6, 0.40, 0.6, 150);
  for (int k = 0; k < away; ++k, t += 400) g.drag(t, 1, 0.40, 0.6, 0.20, 0.6, 150);
  // Finger 0 still holds: it carries the stack over and lets go.
  const int n = 50;
  for (int k = 1; k <= n; ++k) g.at(t + k * 16, TouchKind::Move, 0, 0.72 + (kLeftX - 0.72) * k / n, 0.45);
  g.at(t + n * 16 + 16, TouchKind::Up, 0, kLeftX, 0.45);
  s.run(g);
}

TEST(Reader, FingerBookmarkingCarriesSixLeaves) {
  Session s;
  bookmark(s, 5, 0);
  EXPECT_EQ(s.reader->stats().grip_max, 6);
  EXPECT_EQ(s.reader->stats().turns_forward, 6);
  EXPECT_EQ(s.left(), s.left_before + 6);
  EXPECT_EQ(s.saved.back(), s.left_before + 6);
}

TEST(Reader, SwipeAwayGivesOneBack) {
  Session s;
  bookmark(s, 3, 1);
  EXPECT_EQ(s.reader->stats().grip_max, 4);
  EXPECT_EQ(s.reader->stats().turns_forward, 3);
  EXPECT_EQ(s.left(), s.left_before + 3);
}

// The leaves a swipe adds or gives back travel, one at a time, for about 250 ms: first frame to
// last of each transit, which way it goes, which leaf it is, where it starts and ends.
TEST(Reader, SwipesSendALeafBetweenTheBlockAndTheGrip) {
  Session s;
  bookmark(s, 2, 1);  // two toward the binding (leaves L+1, L+2 join), one away (L+2 goes back)
  EXPECT_EQ(s.reader->stats().grip_max, 3);
  EXPECT_EQ(s.left(), s.left_before + 2);
  struct Run {
    std::size_t first, last;  // frames
  };
  std::vector<Run> runs;
  for (std::size_t f = 0; f < s.transits.size(); ++f) {
    const bool on = s.transits[f].active;
    const bool was = f > 0 && s.transits[f - 1].active &&
                     s.transits[f - 1].start_ms == s.transits[f].start_ms;
    if (on && !was) runs.push_back({f, f});
    if (on) runs.back().last = f;
  }
  ASSERT_EQ(runs.size(), 3u);
  const int L = s.left_before;
  const bool adding[3] = {true, true, false};
  const int leaf[3] = {L + 1, L + 2, L + 2};
  const double swipe_end[3] = {766, 1166, 1566};  // the second finger's lifts
  const double dt = s.sim->params().dt * 1e3;
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const TransitInfo& a = s.transits[runs[std::size_t(k)].first];
    EXPECT_EQ(a.adding, adding[k]);
    EXPECT_EQ(a.leaf, leaf[k]);
    // It starts with the swipe (recognized by its end) and is over within about 300 ms.
    EXPECT_GE(a.start_ms, swipe_end[k] - 200);
    EXPECT_LE(a.start_ms, swipe_end[k]);
    EXPECT_LE(s.times[runs[std::size_t(k)].first] - a.start_ms, dt);
    const double shown = s.times[runs[std::size_t(k)].last] - a.start_ms;
    EXPECT_GT(shown, 200.0);
    EXPECT_LT(shown, 300.0);
    EXPECT_FALSE(s.transits[runs[std::size_t(k)].last + 1].active);
    // Eased, one way: rising into the grip, or going back down to the block.
    for (std::size_t f = runs[std::size_t(k)].first; f < runs[std::size_t(k)].last; ++f) {
      if (adding[k]) {
        EXPECT_LT(s.transits[f].rise, s.transits[f + 1].rise) << "frame " << f;
      } else {
        EXPECT_GT(s.transits[f].rise, s.transits[f + 1].rise) << "frame " << f;
      }
    }
    // The leaf lying on the right block is at the block's top; in the grip it is where the page
    // is (the page is held well above the block, lifted by the first finger).
    const std::size_t lying_end = adding[k] ? runs[std::size_t(k)].first : runs[std::size_t(k)].last;
    const std::size_t held_end = adding[k] ? runs[std::size_t(k)].last : runs[std::size_t(k)].first;
    const double block_top = s.sim->tableHeight() + s.sim->blockThickness(sim::Side::Right);
    EXPECT_NEAR(s.transit_edge_y[lying_end], block_top, 2e-3);
    EXPECT_NEAR(s.transit_edge_y[held_end], s.page_edge_y[held_end], 2e-3);
    EXPECT_GT(s.page_edge_y[held_end] - block_top, 0.01);
  }
  // After the last one the grip falls and turns; nothing travels any more, and the reader came
  // to rest.
  EXPECT_FALSE(s.transits.back().active);
  EXPECT_FALSE(s.reader->transitLeaf().active);
  EXPECT_FALSE(s.reader->busy());
}

// A long press grows the grip while the page still lies on its block: each leaf's travel starts
// and ends where it lies (the grip lies there too).
TEST(Reader, StackGrabLeavesTravelWhereTheyLie) {
  Session s;
  Script g;
  g.at(0, TouchKind::Down, 0, kRightX, kMidY);
  g.at(450, TouchKind::Move, 0, kRightX + 0.0005, kMidY);
  g.at(750, TouchKind::Up, 0, kRightX + 0.0005, kMidY);  // 1 leaf at 500 ms, then 3 by 700 ms
  s.run(g);
  int frames_on = 0;
  for (std::size_t f = 0; f < s.transits.size(); ++f)
    if (s.transits[f].active) {
      ++frames_on;
      EXPECT_TRUE(s.transits[f].adding);
      EXPECT_LT(std::abs(s.transit_edge_y[f] - s.page_edge_y[f]), 2e-3) << "frame " << f;
    }
  EXPECT_GT(frames_on, 10);
  EXPECT_EQ(s.reader->stats().grip_max, 3);
}

TEST(Reader, StackGrabGrowsWhileHeld) {
  // 500 ms still, then a leaf every 100 ms: at 900 ms the grip is 5 leaves; then the drag.
  Session s;
  Script g;
  g.at(0, TouchKind::Down, 0, kRightX, kMidY);
  g.at(450, TouchKind::Move, 0, kRightX + 0.0005, kMidY);  // within 2 mm: still a press
  g.at(950, TouchKind::Move, 0, kRightX + 0.0005, kMidY);
  const int n = 50;
  for (int k = 1; k <= n; ++k) g.at(950 + k * 16, TouchKind::Move, 0, kRightX + (kLeftX - kRightX) * k / n, kMidY);
  g.at(950 + n * 16 + 16, TouchKind::Up, 0, kLeftX, kMidY);
  s.run(g);
  EXPECT_EQ(s.reader->stats().grip_max, 5);
  EXPECT_EQ(s.reader->stats().turns_forward, 5);
  EXPECT_EQ(s.left(), s.left_before + 5);
}

TEST(Reader, SecondFingerNeverDropsThePage) {
  Session s;
  Script g;
  g.drag(0, 0, kRightX, kMidY, 0.70, 0.45, 300, false);
  g.at(400, TouchKind::Down, 1, 0.3, 0.3);  // a second finger lands and rests
  g.at(420, TouchKind::Down, 2, 0.3, 0.8);  // a third one too: ignored
  s.run(g, 0.5, false);  // not to rest: the page is held
  EXPECT_TRUE(s.sim->hasActivePage());
  EXPECT_TRUE(s.sim->grabbed());
  EXPECT_EQ(s.sim->activeLeaves(), 1);
}

TEST(Reader, CancelledDragLosesTheHandsSwing) {
  // The same stroke, ended by a lift or by a cancel (unplug, revoke) at t = 410 ms. Lifted, the
  // page keeps the hand's swing toward the binding for a while; cancelled, it falls back from
  // rest at once: its fore-edge never moves on toward the turn, and stays behind the lifted
  // one's (the one-Newton-step page lags the hand, so the swing is small: 1-4 mm here).
  auto stroke = [](TouchKind end) {
    // The first 400 ms of the 800 ms drag of a page turn: the page swings up behind the hand.
    Script g;
    g.drag(0, 0, kRightX, kMidY, 0.5, kMidY, 400, false);
    g.at(410, end, 0, 0.5, kMidY);
    return g;
  };
  Session released, cancelled;
  released.run(stroke(TouchKind::Up));
  cancelled.run(stroke(TouchKind::Cancel));
  const std::size_t after = 25;  // the frame at 416.7 ms, the first after the end at 410 ms
  ASSERT_GT(cancelled.edge_x.size(), after + 8);
  ASSERT_EQ(released.edge_x[after - 1], cancelled.edge_x[after - 1]);  // the same stroke
  double behind = 0;
  for (std::size_t f = after; f <= after + 8; ++f) {
    EXPECT_GE(cancelled.edge_x[f], cancelled.edge_x[after - 1]) << "frame " << f;
    behind += (cancelled.edge_x[f] - released.edge_x[f]) / 9;
  }
  // m, on average over the 9 frames (frame by frame the two pages' wobble may cross: float
  // arithmetic differs between x86-64 and aarch64)
  EXPECT_GT(behind, 1e-3);
  EXPECT_EQ(cancelled.left(), cancelled.left_before);
  EXPECT_EQ(cancelled.reader->stats().turns_forward, 0);
}

TEST(Reader, AnEventShowsInTheFirstFrameAfterIt) {
  Session s;
  const double dt = s.sim->params().dt * 1e3;
  // The drag passes the pan threshold at t = 105 ms: the frame at 6 dt = 100 ms is before it,
  // the frame at 7 dt = 116.7 ms the first after it.
  std::vector<TouchEvent> ev = {{90, TouchKind::Down, 0, float(kRightX), 0.5f},
                                {105, TouchKind::Move, 0, float(kRightX - 0.04), 0.5f}};  // 6 mm
  std::size_t next = 0;
  for (int f = 0; f <= 7; ++f) {
    const double t = f * dt;
    const std::size_t first = next;
    while (next < ev.size() && ev[next].t_ms <= t) ++next;
    s.reader->input(ev.data() + first, int(next - first));
    s.reader->frame(t);
    if (f == 6) {
      EXPECT_FALSE(s.sim->grabbed()) << "frame " << f;
    }
    if (f == 7) {
      EXPECT_TRUE(s.sim->grabbed()) << "frame " << f;
    }
  }
}

TEST(Reader, AtRestNothingIsBusyAndNothingAllocates) {
  Session s;
  Script g;
  g.drag(0, 0, kRightX, kMidY, kLeftX, kMidY, 800);
  g.tap(3000, 0.1, kMidY);
  g.at(5000, TouchKind::Down, 0, kRightX, kMidY);  // a long press, then a drag
  for (int k = 1; k <= 40; ++k) g.at(5800 + 16 * k, TouchKind::Move, 0, kRightX - 0.015 * k, kMidY);
  g.at(5800 + 16 * 41, TouchKind::Up, 0, kRightX - 0.6, kMidY);
  const long before = test::allocationCount();
  s.run(g);
  EXPECT_EQ(test::allocationCount() - before, 0);
  EXPECT_FALSE(s.reader->busy());
  EXPECT_LT(s.reader->nextDeadlineMs(), 0.0);
  EXPECT_GT(s.reader->stats().turns_forward, 1);
}

// The page in hand on screen (issue 11): every node of the page in hand, every frame, projected
// through the camera on screen. On the landscape spread it never leaves the screen; on the
// portrait page view it leaves only over the binding (the screen's left edge): a node may be
// left of the screen, but no node right of it, and none above or below it unless it is already
// past the left edge.
namespace on_screen {

struct Screen {
  const char* name;
  int w, h;
  view::CameraView view;
};
const Screen kPortraitPage{"1404x1872, page camera", 1404, 1872, view::CameraView::Page};
const Screen kLandscapeSpread{"1872x1404, spread camera", 1872, 1404, view::CameraView::Spread};
void PrintTo(const Screen& s, std::ostream* os) { *os << s.name; }

// Where the page in hand went on screen over a run (normalized screen coordinates).
struct Reach {
  float min_x = 1e9f, max_x = -1e9f, min_y = 1e9f, max_y = -1e9f;  // every node
  float vis_min_y = 1e9f, vis_max_y = -1e9f;  // nodes not past the left edge (sx >= 0)
  long frames_in_hand = 0, behind_eye = 0;
  double t_max_x = 0, t_min_y = 0, t_max_y = 0;  // when (ms) the extremes were reached
};

std::ostream& operator<<(std::ostream& os, const Reach& r) {
  return os << "x [" << r.min_x << ", " << r.max_x << "] (max at " << r.t_max_x << " ms), y [" << r.min_y
            << ", " << r.max_y << "], y right of the left edge [" << r.vis_min_y << " at " << r.t_min_y
            << " ms, " << r.vis_max_y << " at " << r.t_max_y << " ms], " << r.frames_in_hand
            << " frames in hand";
}

Reach replay(Session& s, const Script& g) {
  Reach r;
  s.after_frame = [&](double t) {
    if (!s.sim->hasActivePage()) return;
    ++r.frames_in_hand;
    for (int i = 0; i <= s.sim->gridX(); ++i)
      for (int j = 0; j <= s.sim->gridY(); ++j) {
        const Eigen::Vector2f p = s.camera.project(s.sim->pageNode(i, j).cast<float>());
        if (!p.allFinite()) {
          ++r.behind_eye;
          continue;
        }
        r.min_x = std::min(r.min_x, p.x());
        r.min_y = std::min(r.min_y, p.y());
        r.max_y = std::max(r.max_y, p.y());
        if (p.x() > r.max_x) r.max_x = p.x(), r.t_max_x = t;
        if (p.x() < 0.0f) continue;
        if (p.y() < r.vis_min_y) r.vis_min_y = p.y(), r.t_min_y = t;
        if (p.y() > r.vis_max_y) r.vis_max_y = p.y(), r.t_max_y = t;
      }
  };
  s.run(g);
  s.after_frame = nullptr;
  return r;
}

void expectOnScreen(const Screen& sc, const Reach& r, const std::string& what) {
  SCOPED_TRACE(std::string(sc.name) + ", " + what);
  EXPECT_GT(r.frames_in_hand, 0) << r;
  EXPECT_EQ(r.behind_eye, 0) << r;
  EXPECT_LE(r.max_x, 1.0f) << r;
  EXPECT_GE(r.vis_min_y, 0.0f) << r;
  EXPECT_LE(r.vis_max_y, 1.0f) << r;
  if (sc.view == view::CameraView::Page) return;  // past the left edge: anywhere
  EXPECT_GE(r.min_x, 0.0f) << r;
  EXPECT_GE(r.min_y, 0.0f) << r;
  EXPECT_LE(r.max_y, 1.0f) << r;
}

// The camera on screen is the view asked for, at rest: on the page view the binding lies on the
// screen's left edge, the left block off it, the recto over most of the width.
void expectView(const Screen& sc, const Session& s) {
  SCOPED_TRACE(sc.name);
  const float w = float(s.sim->params().width), h = float(s.sim->params().height);
  const Eigen::Vector2f binding = s.camera.project({0.0f, 0.0f, 0.5f * h});
  const Eigen::Vector2f fore = s.camera.project({w, 0.0f, 0.5f * h});
  const Eigen::Vector2f left = s.camera.project({-0.02f * w, 0.0f, 0.5f * h});
  if (sc.view == view::CameraView::Page) {
    EXPECT_NEAR(binding.x(), 0.0f, 0.01f);
    EXPECT_LT(left.x(), 0.0f);
    EXPECT_GT(fore.x(), 0.75f);
  } else {
    EXPECT_NEAR(binding.x(), 0.5f, 0.01f);
    EXPECT_GT(left.x(), 0.0f);
  }
}

Script fromFile(const std::string& name) {
  Script g;
  g.ev = input::loadGestureFile(std::string(FOLIO_SOURCE_DIR) + "/assets/sample/" + name);
  return g;
}

// A point of the book on this session's screen, kept on the glass (a finger cannot be off it).
Eigen::Vector2f onGlass(const Session& s, float x, float z) {
  const float top = float(s.sim->tableHeight() + s.sim->blockThickness(x < 0 ? sim::Side::Left : sim::Side::Right));
  const Eigen::Vector2f p = s.camera.project({x, top, z});
  return p.cwiseMax(0.0f).cwiseMin(1.0f);
}

class PageOnScreen : public ::testing::TestWithParam<Screen> {};

TEST_P(PageOnScreen, GestureFilesStayOnScreen) {
  for (const char* file : {"turn.gesture", "tour.gesture", "tour-portrait.gesture"}) {
    Session s(GetParam().view, GetParam().w, GetParam().h);
    expectView(GetParam(), s);
    const Reach r = replay(s, fromFile(file));
    expectOnScreen(GetParam(), r, file);
    // On the page view the turn carries the page out over the binding's edge.
    if (GetParam().view == view::CameraView::Page) {
      EXPECT_LT(r.min_x, 0.0f) << file;
    }
    EXPECT_GE(s.reader->stats().turns_forward, 1) << file;  // the page did cross the binding
    if (std::string(file) == "tour-portrait.gesture") {
      EXPECT_EQ(s.reader->stats().turns_back, 1);  // its tap on the left third
    }
  }
}

TEST_P(PageOnScreen, TapTurnsStayOnScreen) {
  Session s(GetParam().view, GetParam().w, GetParam().h);
  Script g;
  g.tap(0, 0.9, kMidY);     // the right part of the screen: forward
  g.tap(3000, 0.1, kMidY);  // the left part: back
  g.tap(6000, 0.1, kMidY);
  expectView(GetParam(), s);
  const Reach r = replay(s, g);
  expectOnScreen(GetParam(), r, "taps");
  EXPECT_EQ(s.reader->stats().turns_forward, 1);
  EXPECT_EQ(s.reader->stats().turns_back, 2);
}

TEST_P(PageOnScreen, ExtremeDragsStayOnScreen) {
  const float w = 0.148f, h = 0.210f;  // the sample book's page
  struct Case {
    const char* name;
    std::function<void(const Session&, Script&)> make;
  };
  const Case cases[] = {
      // A corner taken and pulled to the screen's opposite corner, held, let go.
      {"corner to the far corner",
       [&](const Session& s, Script& g) {
         const Eigen::Vector2f a = onGlass(s, 0.97f * w, 0.02f * h);
         g.drag(0, 0, a.x(), a.y(), 0.0, 1.0, 400, false);
         g.at(1400, TouchKind::Up, 0, 0.0, 1.0);
       }},
      {"bottom corner to the top",
       [&](const Session& s, Script& g) {
         const Eigen::Vector2f a = onGlass(s, 0.97f * w, 0.98f * h);
         g.drag(0, 0, a.x(), a.y(), 0.3, 0.0, 300);
       }},
      // The finger far beyond the page: to the screen's left edge fast and to its top.
      {"far target, fast",
       [&](const Session& s, Script& g) {
         const Eigen::Vector2f a = onGlass(s, 0.9f * w, 0.5f * h);
         g.drag(0, 0, a.x(), a.y(), 0.0, 0.5, 100, false);
         g.drag(200, 0, 0.0, 0.5, 0.0, 0.0, 200, false);
         g.at(1200, TouchKind::Up, 0, 0.0, 0.0);
       }},
      {"far target up and back",
       [&](const Session& s, Script& g) {
         const Eigen::Vector2f a = onGlass(s, 0.9f * w, 0.5f * h);
         g.drag(0, 0, a.x(), a.y(), 0.5, 0.0, 150, false);
         g.drag(300, 0, 0.5, 0.0, 1.0, 1.0, 150);
       }},
      // A jumping target (a glitching panel): across the screen in single events.
      {"jumping target",
       [&](const Session& s, Script& g) {
         const Eigen::Vector2f a = onGlass(s, 0.9f * w, 0.5f * h);
         g.at(0, TouchKind::Down, 0, a.x(), a.y());
         const float xs[] = {0.0f, 1.0f, 0.0f, 1.0f, 0.2f, 0.9f, 0.0f, 0.5f};
         const float ys[] = {0.0f, 1.0f, 1.0f, 0.0f, 0.5f, 0.1f, 0.9f, 0.5f};
         for (int k = 0; k < 24; ++k) g.at(60 + 40 * k, TouchKind::Move, 0, xs[k % 8], ys[(k + 3) % 8]);
         g.at(60 + 40 * 24, TouchKind::Up, 0, 0.0, 0.5);
       }},
  };
  for (const Case& c : cases) {
    Session s(GetParam().view, GetParam().w, GetParam().h);
    expectView(GetParam(), s);
    Script g;
    c.make(s, g);
    expectOnScreen(GetParam(), replay(s, g), c.name);
  }
}

INSTANTIATE_TEST_SUITE_P(Screens, PageOnScreen, ::testing::Values(kPortraitPage, kLandscapeSpread),
                         [](const ::testing::TestParamInfo<Screen>& i) {
                           return i.param.view == view::CameraView::Page ? std::string("PortraitPage")
                                                                         : std::string("LandscapeSpread");
                         });

}  // namespace on_screen

}  // namespace
}  // namespace folio::reader
