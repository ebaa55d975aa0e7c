// The evdev decoder on raw event sequences: protocols B and A, single touch, absolute pointers,
// pens, palms, page keys, the panel transforms, timestamps and extreme axis values. Each test
// checks the exact decoded events (as folio-touch script lines).
#include <gtest/gtest.h>

#include <climits>
#include <cmath>

#include "evdev_test_util.h"
#include "support/alloc_counter.h"

namespace folio::test {
namespace {

TEST(EvdevProtocolB, SeveralSlots) {
  Events e;
  e.at(0).slot(0).tid(10).xy(100, 200).key(BTN_TOUCH, 1).st(100, 200).syn();
  e.at(10).slot(1).tid(11).xy(500, 600).syn();
  e.at(20).slot(0).xy(110, 210).slot(1).abs(ABS_MT_POSITION_X, 520).slot(2).tid(12).xy(900, 900).syn();
  e.at(30).slot(1).tid(-1).slot(0).tid(-1).syn();
  e.at(40).slot(2).xy(800, 850).syn();
  e.at(50).tid(-1).key(BTN_TOUCH, 0).syn();
  EXPECT_EQ(decode(panelB(), e),
            "0 down 0 0.1 0.2\n"
            "10 down 1 0.5 0.6\n"
            "20 move 0 0.11 0.21\n"
            "20 move 1 0.52 0.6\n"
            "20 down 2 0.9 0.9\n"
            "30 up 0 0.11 0.21\n"
            "30 up 1 0.52 0.6\n"
            "40 move 2 0.8 0.85\n"
            "50 up 2 0.8 0.85\n");
}

TEST(EvdevProtocolB, FirstFrameIsInTheDevicesCurrentSlot) {
  DeviceCaps caps = panelB();
  caps.abs[ABS_MT_SLOT].value = 3;  // EVIOCGABS(ABS_MT_SLOT).value / the recording's "# Value"
  Events e;
  e.at(0).tid(7).xy(250, 750).syn();
  e.at(8).tid(-1).syn();
  EXPECT_EQ(decode(caps, e), "0 down 3 0.25 0.75\n8 up 3 0.25 0.75\n");
}

TEST(EvdevProtocolB, SlotEndedWithoutSlotEvent) {
  Events e;
  e.at(0).slot(4).tid(1).xy(100, 100).syn();
  e.at(5).slot(1).tid(2).xy(200, 200).syn();
  e.at(10).tid(-1).syn();  // no ABS_MT_SLOT: the current slot (1) ends
  e.at(15).slot(4).tid(-1).syn();
  EXPECT_EQ(decode(panelB(), e),
            "0 down 4 0.1 0.1\n"
            "5 down 1 0.2 0.2\n"
            "10 up 1 0.2 0.2\n"
            "15 up 4 0.1 0.1\n");
}

TEST(EvdevProtocolB, TrackingIdChangeIsUpThenDown) {
  Events e;
  e.at(0).slot(0).tid(5).xy(100, 100).syn();
  e.at(10).xy(150, 150).tid(6).xy(800, 800).syn();  // N -> M without -1 in between
  e.at(20).tid(-1).syn();
  EXPECT_EQ(decode(panelB(), e),
            "0 down 0 0.1 0.1\n"
            "10 up 0 0.15 0.15\n"
            "10 down 0 0.8 0.8\n"
            "20 up 0 0.8 0.8\n");
}

TEST(EvdevProtocolB, DoubleMinusOneAndRepeatedIdAreDropped) {
  Events e;
  e.at(0).slot(0).tid(-1).syn();
  e.at(5).tid(3).xy(300, 300).syn();
  e.at(10).tid(-1).syn();
  e.at(15).tid(-1).syn();
  e.at(20).tid(4).xy(400, 400).syn();
  e.at(25).tid(4).abs(ABS_MT_POSITION_X, 410).syn();
  EXPECT_EQ(decode(panelB(), e),
            "5 down 0 0.3 0.3\n"
            "10 up 0 0.3 0.3\n"
            "20 down 0 0.4 0.4\n"
            "25 move 0 0.41 0.4\n");
}

TEST(EvdevProtocolB, SlotsOutOfRangeAreIgnored) {
  Events e;
  e.at(0).slot(7).tid(9).xy(500, 500).syn();  // the panel has slots 0..4
  e.at(5).slot(-1).tid(10).xy(100, 100).syn();
  e.at(10).slot(2).tid(11).xy(200, 200).syn();
  e.at(15).slot(70).tid(-1).xy(0, 0).slot(2).abs(ABS_MT_POSITION_X, 250).syn();
  EXPECT_EQ(decode(panelB(5), e), "10 down 2 0.2 0.2\n15 move 2 0.25 0.2\n");
}

TEST(EvdevProtocolB, NeverTakesPositionsFromSingleTouchAxes) {
  Events e;
  e.at(0).slot(0).tid(1).xy(100, 100).key(BTN_TOUCH, 1).st(900, 900).syn();
  e.at(10).st(800, 800).syn();
  e.at(20).key(BTN_TOUCH, 0).syn();  // protocol B contacts end with their tracking id only
  e.at(30).tid(-1).syn();
  EXPECT_EQ(decode(panelB(), e), "0 down 0 0.1 0.1\n30 up 0 0.1 0.1\n");
}

TEST(EvdevProtocolB, MoreContactsThanOutputSlotsWaitForAFreeOne) {
  Events e;
  e.at(0);
  for (int s = 0; s < 11; ++s) e.slot(s).tid(100 + s).xy(50 * s, 500);
  e.syn();
  e.at(10).slot(3).tid(-1).syn();
  EXPECT_EQ(decode(panelB(20), e),
            "0 down 0 0 0.5\n0 down 1 0.05 0.5\n0 down 2 0.1 0.5\n0 down 3 0.15 0.5\n0 down 4 0.2 0.5\n"
            "0 down 5 0.25 0.5\n0 down 6 0.3 0.5\n0 down 7 0.35 0.5\n0 down 8 0.4 0.5\n0 down 9 0.45 0.5\n"
            "10 up 3 0.15 0.5\n10 down 3 0.5 0.5\n");  // device slot 10 gets the freed output slot
}

TEST(EvdevProtocolA, EmptyFramesLiftEverything) {
  Events e;
  e.at(0).xy(100, 100).mt().xy(900, 900).mt().key(BTN_TOUCH, 1).syn();
  e.at(10).xy(110, 110).mt().xy(890, 890).mt().syn();
  e.at(20).xy(890, 880).mt().xy(120, 120).mt().syn();  // other order: followed by position
  e.at(30).mt().syn();                                  // an empty SYN_MT_REPORT frame
  e.at(40).xy(500, 500).mt().syn();
  e.at(50).syn();  // a frame with nothing at all
  EXPECT_EQ(decode(panelA(), e),
            "0 down 0 0.1 0.1\n"
            "0 down 1 0.9 0.9\n"
            "10 move 0 0.11 0.11\n"
            "10 move 1 0.89 0.89\n"
            "20 move 0 0.12 0.12\n"
            "20 move 1 0.89 0.88\n"
            "30 up 0 0.12 0.12\n"
            "30 up 1 0.89 0.88\n"
            "40 down 0 0.5 0.5\n"
            "50 up 0 0.5 0.5\n");
}

TEST(EvdevProtocolA, BtnTouchZeroAloneLiftsEverything) {
  Events e;
  e.at(0).tid(0).xy(100, 100).mt().tid(1).xy(900, 900).mt().key(BTN_TOUCH, 1).syn();
  e.at(10).key(BTN_TOUCH, 0).syn();
  // Kobo "snow": the contact is reported once more with the lift.
  e.at(20).tid(0).xy(300, 300).mt().key(BTN_TOUCH, 1).syn();
  e.at(30).tid(0).xy(300, 300).mt().key(BTN_TOUCH, 0).syn();
  EXPECT_EQ(decode(panelA(true), e),
            "0 down 0 0.1 0.1\n"
            "0 down 1 0.9 0.9\n"
            "10 up 0 0.1 0.1\n"
            "10 up 1 0.9 0.9\n"
            "20 down 0 0.3 0.3\n"
            "30 up 0 0.3 0.3\n");
}

TEST(EvdevProtocolA, TrackingIdsKeepContactsApart) {
  Events e;
  e.at(0).tid(7).xy(100, 100).mt().tid(8).xy(120, 120).mt().syn();
  e.at(10).tid(8).xy(110, 110).mt().tid(7).xy(130, 130).mt().syn();  // they cross
  e.at(20).tid(8).xy(110, 110).mt().syn();
  EXPECT_EQ(decode(panelA(true), e),
            "0 down 7 0.1 0.1\n"
            "0 down 8 0.12 0.12\n"
            "10 move 7 0.13 0.13\n"
            "10 move 8 0.11 0.11\n"
            "20 up 7 0.13 0.13\n");
}

TEST(EvdevProtocolA, TouchMajorZeroJumpsAndKeyFrames) {
  DeviceCaps caps = panelA();
  caps.set(EV_KEY, KEY_PAGEDOWN);
  Events e;
  e.at(0).xy(100, 100).abs(ABS_MT_TOUCH_MAJOR, 10).mt().syn();
  e.at(10).xy(120, 100).abs(ABS_MT_TOUCH_MAJOR, 0).mt().syn();  // Kobo "phoenix" lift
  e.at(20).xy(100, 100).mt().syn();
  e.at(30).xy(900, 900).mt().syn();  // too far for the same finger
  e.at(40).key(KEY_PAGEDOWN, 1).syn();  // a key frame leaves the contacts alone
  e.at(45).key(KEY_PAGEDOWN, 0).syn();
  e.at(50).xy(900, 900).abs(ABS_MT_TOOL_TYPE, MT_TOOL_PALM).mt().syn();
  e.at(60).xy(900, 900).abs(ABS_MT_TOOL_TYPE, MT_TOOL_PALM).mt().syn();
  EXPECT_EQ(decode(caps, e),
            "0 down 0 0.1 0.1\n"
            "10 up 0 0.12 0.1\n"
            "20 down 0 0.1 0.1\n"
            "30 up 0 0.1 0.1\n"
            "30 down 0 0.9 0.9\n"
            "40 key forward\n"
            "50 cancel 0 0.9 0.9\n");
}

TEST(EvdevSingleTouch, BtnTouch) {
  Events e;
  e.at(0).st(100, 200).key(BTN_TOUCH, 1).syn();
  e.at(10).abs(ABS_X, 150).syn();
  e.at(20).key(BTN_TOUCH, 0).syn();
  e.at(30).st(500, 500).syn();
  EXPECT_EQ(decode(panelSingle(), e), "0 down 0 0.1 0.2\n10 move 0 0.15 0.2\n20 up 0 0.15 0.2\n");
}

TEST(EvdevSingleTouch, AbsolutePointerWithBtnLeft) {
  DeviceCaps caps = panelSingle(BTN_LEFT);  // QEMU's usb/virtio tablet
  caps.set(EV_KEY, BTN_RIGHT);
  caps.set(EV_REL, REL_WHEEL);
  Events e;
  e.at(0).st(300, 400).syn();  // pointer motion without a button: no contact
  e.at(5).raw(EV_REL, REL_WHEEL, 1).syn();
  e.at(10).key(BTN_LEFT, 1).syn();
  e.at(20).abs(ABS_X, 350).syn();
  e.at(25).key(BTN_RIGHT, 1).syn();
  e.at(30).key(BTN_LEFT, 0).syn();
  EXPECT_EQ(decode(caps, e), "10 down 0 0.3 0.4\n20 move 0 0.35 0.4\n30 up 0 0.35 0.4\n");
}

TEST(EvdevPen, HoverThenContactSingleTouch) {
  DeviceCaps caps = panelSingle();
  caps.set(EV_KEY, BTN_TOOL_PEN);
  axis(caps, ABS_PRESSURE, 0, 2047);
  axis(caps, ABS_DISTANCE, 0, 63);
  Events e;
  e.at(0).key(BTN_TOOL_PEN, 1).st(100, 100).abs(ABS_DISTANCE, 20).syn();
  e.at(10).st(200, 200).syn();
  e.at(20).key(BTN_TOUCH, 1).abs(ABS_PRESSURE, 300).abs(ABS_DISTANCE, 0).syn();
  e.at(30).abs(ABS_X, 250).syn();
  e.at(40).key(BTN_TOUCH, 0).abs(ABS_PRESSURE, 0).syn();
  e.at(50).abs(ABS_X, 300).syn();
  e.at(60).key(BTN_TOOL_PEN, 0).syn();
  EXPECT_EQ(decode(caps, e), "20 down 0 0.2 0.2\n30 move 0 0.25 0.2\n40 up 0 0.25 0.2\n");
}

TEST(EvdevPen, HoverThenContactMultitouch) {
  DeviceCaps caps = panelB();
  axis(caps, ABS_MT_PRESSURE, 0, 255);
  axis(caps, ABS_MT_DISTANCE, 0, 10);
  Events e;
  e.at(0).slot(0).tid(1).abs(ABS_MT_TOOL_TYPE, MT_TOOL_PEN).xy(100, 100).abs(ABS_MT_DISTANCE, 5).syn();
  e.at(10).abs(ABS_MT_DISTANCE, 0).syn();  // touching distance, but a pen needs pressure
  e.at(20).abs(ABS_MT_PRESSURE, 50).syn();
  e.at(30).abs(ABS_MT_PRESSURE, 0).syn();
  e.at(40).tid(-1).syn();
  e.at(50).slot(1).tid(2).xy(500, 500).abs(ABS_MT_DISTANCE, 3).syn();  // a finger hovering
  e.at(60).abs(ABS_MT_DISTANCE, 0).syn();
  EXPECT_EQ(decode(caps, e), "20 down 0 0.1 0.1\n30 up 0 0.1 0.1\n60 down 1 0.5 0.5\n");
}

TEST(EvdevPalm, NeverGrabsAndCancelsAContactThatBecomesOne) {
  Events e;
  e.at(0).slot(0).tid(1).abs(ABS_MT_TOOL_TYPE, MT_TOOL_PALM).xy(100, 100).syn();
  e.at(10).xy(150, 150).abs(ABS_MT_TOOL_TYPE, MT_TOOL_FINGER).syn();  // still that palm
  e.at(20).slot(1).tid(2).xy(500, 500).syn();
  e.at(30).abs(ABS_MT_TOOL_TYPE, MT_TOOL_PALM).syn();
  e.at(40).abs(ABS_MT_TOOL_TYPE, MT_TOOL_FINGER).xy(600, 600).syn();
  e.at(50).tid(-1).slot(0).tid(-1).syn();
  e.at(60).slot(1).tid(3).xy(700, 700).syn();
  EXPECT_EQ(decode(panelB(), e), "20 down 1 0.5 0.5\n30 cancel 1 0.5 0.5\n60 down 1 0.7 0.7\n");
}

TEST(EvdevPageKeys, PressOnlyNoAutorepeat) {
  Events e;
  e.at(0).key(KEY_PAGEDOWN, 1).syn();
  e.at(5).key(KEY_PAGEDOWN, 2).syn();  // autorepeat: a held key turns one leaf
  e.at(10).key(KEY_PAGEDOWN, 0).syn();
  e.at(20).key(KEY_PREVIOUS, 1).syn();
  e.at(25).key(KEY_PREVIOUS, 0).syn();
  e.at(30).key(KEY_NEXTSONG, 1).key(KEY_PREVIOUSSONG, 1).syn();
  e.at(35).key(KEY_PAGEUP, 1).key(KEY_NEXT, 1).syn();
  e.at(40).key(KEY_POWER, 1).syn();
  EXPECT_EQ(decode(pageKeys(), e),
            "0 key forward\n20 key back\n30 key forward\n30 key back\n35 key back\n35 key forward\n");
}

TEST(EvdevPageKeys, AfterTheFramesTouches) {
  DeviceCaps caps = panelB();
  caps.set(EV_KEY, KEY_NEXT);
  Events e;
  e.at(0).key(KEY_NEXT, 1).slot(0).tid(1).xy(100, 100).syn();
  EXPECT_EQ(decode(caps, e), "0 down 0 0.1 0.1\n0 key forward\n");
}

TEST(EvdevTransform, AllEight) {
  DeviceCaps caps = panelB(10, 1000, 2000);  // x and y ranges differ: the swap takes them along
  Events e;
  e.at(0).slot(0).tid(1).xy(100, 1500).syn();
  struct Case {
    bool swap, ix, iy;
    const char* want;
  };
  const Case cases[] = {
      {false, false, false, "0 down 0 0.1 0.75\n"}, {false, true, false, "0 down 0 0.9 0.75\n"},
      {false, false, true, "0 down 0 0.1 0.25\n"},  {false, true, true, "0 down 0 0.9 0.25\n"},
      {true, false, false, "0 down 0 0.75 0.1\n"},  {true, true, false, "0 down 0 0.25 0.1\n"},
      {true, false, true, "0 down 0 0.75 0.9\n"},   {true, true, true, "0 down 0 0.25 0.9\n"},
  };
  for (const Case& c : cases) {
    PanelTransform t;
    t.swap_xy = c.swap;
    t.invert_x = c.ix;
    t.invert_y = c.iy;
    EXPECT_EQ(decode(caps, e, t), c.want) << "swap " << c.swap << " invert-x " << c.ix << " invert-y " << c.iy;
  }
}

TEST(EvdevTimestamps, BackwardsAreClamped) {
  Events e;
  e.at(100).slot(0).tid(1).xy(100, 100).syn();
  e.at(50).xy(200, 200).syn();
  e.at(120).xy(300, 300).syn();
  e.at(-5).tid(-1).syn();
  EXPECT_EQ(decode(panelB(), e),
            "100 down 0 0.1 0.1\n100 move 0 0.2 0.2\n120 move 0 0.3 0.3\n120 up 0 0.3 0.3\n");
}

TEST(EvdevExtremeAxes, NeverNaNNeverOutOfRange) {
  DeviceCaps caps = panelB();
  caps.abs[ABS_MT_POSITION_X].minimum = INT_MIN;
  caps.abs[ABS_MT_POSITION_X].maximum = INT_MAX;
  caps.abs[ABS_MT_POSITION_Y].minimum = 5;
  caps.abs[ABS_MT_POSITION_Y].maximum = 5;  // min == max
  Events e;
  e.at(0).slot(0).tid(1).xy(INT_MAX, INT_MIN).syn();
  e.at(1).xy(INT_MIN, INT_MAX).syn();
  e.at(2).xy(0, 5).syn();
  e.at(3).tid(-1).syn();
  EXPECT_EQ(decode(caps, e), "0 down 0 1 0.5\n1 move 0 0 0.5\n2 move 0 0.5 0.5\n3 up 0 0.5 0.5\n");

  DeviceCaps upside = panelSingle();
  upside.abs[ABS_X].minimum = 100;
  upside.abs[ABS_X].maximum = -100;  // max < min: degenerate
  upside.abs[ABS_Y].minimum = 0;
  upside.abs[ABS_Y].maximum = 10;
  Events s;
  s.at(0).st(INT_MAX, INT_MAX).key(BTN_TOUCH, 1).syn();
  s.at(1).st(INT_MIN, -7).syn();
  for (bool swap : {false, true}) {
    PanelTransform t;
    t.swap_xy = t.invert_x = t.invert_y = swap;
    TouchDecoder d(upside, t);
    for (const RawEvent& r : s.ev) {
      for (const input::TouchEvent& o : d.feed(r)) {
        EXPECT_TRUE(std::isfinite(o.x) && o.x >= 0.0f && o.x <= 1.0f) << o.x;
        EXPECT_TRUE(std::isfinite(o.y) && o.y >= 0.0f && o.y <= 1.0f) << o.y;
        EXPECT_FALSE(std::signbit(o.x) || std::signbit(o.y));
      }
    }
  }
  EXPECT_EQ(decode(upside, s), "0 down 0 0.5 1\n1 move 0 0.5 0\n");
}

TEST(EvdevSynDropped, ARecordingDiscardsToTheNextReportAndGoesOn) {
  TouchDecoder d(panelB(), {});
  Events e;
  e.at(0).slot(0).tid(1).xy(100, 100).syn();
  e.at(10).dropped().xy(900, 900).tid(-1);
  e.at(11).syn();
  e.at(20).xy(200, 200).syn();
  std::vector<input::TouchEvent> out;
  int resyncs = 0;
  for (const RawEvent& r : e.ev) {
    for (const input::TouchEvent& o : d.feed(r)) out.push_back(o);
    resyncs += d.takeResync();
  }
  EXPECT_EQ(resyncs, 1);
  EXPECT_EQ(text(out), "0 down 0 0.1 0.1\n20 move 0 0.2 0.2\n");
}

TEST(EvdevDecoder, NoAllocationPerEvent) {
  Events e;
  for (int i = 0; i < 200; ++i) {
    e.at(i).slot(i % 3).tid(i % 7 == 0 ? -1 : 1 + i % 3).xy(i * 3, 1000 - i * 2).syn();
    if (i % 11 == 0) e.key(KEY_PAGEDOWN, 1).syn().key(KEY_PAGEDOWN, 0).syn();
  }
  DeviceCaps caps = panelB();
  caps.set(EV_KEY, KEY_PAGEDOWN);
  TouchDecoder d(caps, {});
  long events = 0;
  const long before = allocationCount();
  for (const RawEvent& r : e.ev) events += static_cast<long>(d.feed(r).size());
  platform::evdev::DeviceState state;
  state.slots[0].fill(-1);
  events += static_cast<long>(d.resync(state, 1'000'000).size());
  events += static_cast<long>(d.cancelAll(2'000'000).size());
  EXPECT_EQ(allocationCount() - before, 0);
  EXPECT_GT(events, 100);
}

}  // namespace
}  // namespace folio::test
