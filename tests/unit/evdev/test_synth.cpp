// synth is decode's inverse: decode(synth(G)) gives G back within one axis unit, for protocols
// B, A and single touch, with keys, cancels and panel transforms; and the touch-script extension
// (key, cancel) parses strictly.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/ini.h"
#include "evdev_test_util.h"
#include "platform/linux/evdev/evemu.h"
#include "platform/linux/evdev/recording.h"
#include "platform/linux/evdev/synth.h"

namespace folio::test {
namespace {

using input::TouchKind;
using platform::evdev::decodeRecording;
using platform::evdev::parseTouchScript;
using platform::evdev::Protocol;
using platform::evdev::rangePanel;
using platform::evdev::ScriptEvent;
using platform::evdev::synthesize;

const char* kTwoFingers =
    "# two fingers, a page key, a palm, another touch\n"
    "0 down 0 0.2 0.3\n"
    "16 move 0 0.25 0.35\n"
    "16 down 1 0.7 0.7\n"
    "33 move 0 0.3 0.4\n"
    "33 move 1 0.65 0.72\n"
    "50 up 1 0.65 0.72\n"
    "50 move 0 0.35 0.45\n"
    "66 key forward\n"
    "70 up 0 0.35 0.45\n"
    "80 down 2 0.5 0.5\n"
    "90 cancel 2 0.5 0.5\n"
    "100 down 2 0.6 0.6\n"
    "110.5 up 2 0.6 0.6\n"
    "120 key back\n";

const char* kOneFinger =
    "100 down 0 0.2 0.3\n"
    "120 move 0 0.4 0.5\n"
    "140 up 0 0.45 0.55\n"
    "160 key forward\n"
    "200 down 0 0.9 0.1\n"
    "200.25 move 0 0.91 0.12\n"
    "220 up 0 0.91 0.12\n";

void expectSame(const std::vector<ScriptEvent>& g, const std::vector<input::TouchEvent>& d, double tol) {
  ASSERT_EQ(g.size(), d.size()) << text(d);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const input::TouchEvent& a = g[i].event;
    const input::TouchEvent& b = d[i];
    EXPECT_EQ(a.kind, b.kind) << "event " << i << " (line " << g[i].line << ")";
    EXPECT_NEAR(a.t_ms, b.t_ms, 1e-6) << "event " << i;
    if (a.kind == TouchKind::KeyForward || a.kind == TouchKind::KeyBack) continue;
    EXPECT_EQ(a.slot, b.slot) << "event " << i;
    EXPECT_NEAR(a.x, b.x, tol) << "event " << i;
    EXPECT_NEAR(a.y, b.y, tol) << "event " << i;
  }
}

std::vector<input::TouchEvent> roundTrip(const DeviceCaps& caps, Protocol p, const std::vector<ScriptEvent>& g,
                                         const PanelTransform& t = {}) {
  const std::string rec = synthesize(caps, p, t, g, "g.gesture");
  return decodeRecording(rec, "synth.evemu", t).events;
}

TEST(EvdevSynth, RoundTripProtocolB) {
  const auto g = parseTouchScript(kTwoFingers, "g.gesture");
  expectSame(g, roundTrip(rangePanel(1000, 800, Protocol::MultitouchB), Protocol::MultitouchB, g), 1.0 / 800);
}

TEST(EvdevSynth, RoundTripProtocolA) {
  const auto g = parseTouchScript(kTwoFingers, "g.gesture");
  expectSame(g, roundTrip(rangePanel(1000, 800, Protocol::MultitouchA), Protocol::MultitouchA, g), 1.0 / 800);
}

TEST(EvdevSynth, RoundTripSingleTouch) {
  const auto g = parseTouchScript(kOneFinger, "g.gesture");
  expectSame(g, roundTrip(rangePanel(4095, 4095, Protocol::Single), Protocol::Single, g), 1.0 / 4095);
}

TEST(EvdevSynth, RoundTripThroughEveryTransform) {
  const auto g = parseTouchScript(kTwoFingers, "g.gesture");
  for (int bits = 0; bits < 8; ++bits) {
    PanelTransform t;
    t.swap_xy = bits & 1;
    t.invert_x = bits & 2;
    t.invert_y = bits & 4;
    SCOPED_TRACE(bits);
    expectSame(g, roundTrip(rangePanel(1000, 600, Protocol::MultitouchB), Protocol::MultitouchB, g, t), 1.0 / 600);
  }
}

TEST(EvdevSynth, RoundTripOnARealPanelsDescription) {
  const std::string path = std::string(FOLIO_SOURCE_DIR) + "/tests/data/evemu/atmel-maxtouch.2-fingers-touch-release.evemu";
  const DeviceCaps caps = platform::evdev::readEvemuDescription(path);
  const auto g = parseTouchScript(
      "0 down 0 0.2 0.3\n10 down 1 0.8 0.8\n20 move 0 0.3 0.3\n30 cancel 1 0.8 0.8\n40 up 0 0.3 0.3\n", "g.gesture");
  expectSame(g, roundTrip(caps, Protocol::MultitouchB, g), 1.0 / 479);
  expectSame(g, roundTrip(caps, Protocol::MultitouchA, g), 1.0 / 479);
}

TEST(EvdevSynth, WritesWhatTheKernelWould) {
  const auto g = parseTouchScript("0 down 0 0.5 0.5\n10 move 0 0.5 0.6\n20 up 0 0.5 0.6\n", "g.gesture");
  const std::string rec = synthesize(rangePanel(100, 100, Protocol::MultitouchB), Protocol::MultitouchB, {}, g, "g");
  const std::string events = rec.substr(rec.find("E: "));
  EXPECT_EQ(events,
            "E: 0.000000 0003 0039 0001\t# EV_ABS / ABS_MT_TRACKING_ID   1\n"
            "E: 0.000000 0003 0035 0050\t# EV_ABS / ABS_MT_POSITION_X    50\n"
            "E: 0.000000 0003 0036 0050\t# EV_ABS / ABS_MT_POSITION_Y    50\n"
            "E: 0.000000 0001 014a 0001\t# EV_KEY / BTN_TOUCH            1\n"
            "E: 0.000000 0003 0000 0050\t# EV_ABS / ABS_X                50\n"
            "E: 0.000000 0003 0001 0050\t# EV_ABS / ABS_Y                50\n"
            "E: 0.000000 0000 0000 0000\t# ------------ SYN_REPORT (0) ----------\n"
            "E: 0.010000 0003 0036 0060\t# EV_ABS / ABS_MT_POSITION_Y    60\n"
            "E: 0.010000 0003 0001 0060\t# EV_ABS / ABS_Y                60\n"
            "E: 0.010000 0000 0000 0000\t# ------------ SYN_REPORT (0) ----------\n"
            "E: 0.020000 0003 0039 -001\t# EV_ABS / ABS_MT_TRACKING_ID   -1\n"
            "E: 0.020000 0001 014a 0000\t# EV_KEY / BTN_TOUCH            0\n"
            "E: 0.020000 0000 0000 0000\t# ------------ SYN_REPORT (0) ----------\n");
}

std::string synthError(const DeviceCaps& caps, Protocol p, const char* gesture) {
  try {
    synthesize(caps, p, {}, parseTouchScript(gesture, "g.gesture"), "g.gesture");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(EvdevSynth, WhatAPanelCannotExpressNamesTheLine) {
  EXPECT_EQ(synthError(rangePanel(10, 10, Protocol::Single), Protocol::Single,
                       "0 down 0 0.1 0.1\n5 down 1 0.2 0.2\n"),
            "g.gesture:2: protocol single has one contact: slot 1 goes down while slot 0 is down");
  EXPECT_EQ(synthError(rangePanel(10, 10, Protocol::Single), Protocol::Single, "0 down 0 0.1 0.1\n5 cancel 0 0.1 0.1\n"),
            "g.gesture:2: cancel needs a multitouch panel (protocol a or b) with ABS_MT_TOOL_TYPE");
  DeviceCaps five = panelB(5);
  EXPECT_EQ(synthError(five, Protocol::MultitouchB, "0 down 7 0.1 0.1\n"),
            "g.gesture:1: slot 7 is beyond the panel's 5 slots (ABS_MT_SLOT max 4)");
  EXPECT_EQ(synthError(five, Protocol::MultitouchB, "# keys\n\n3 key back\n"),
            "g.gesture:3: the panel has no page key back (KEY_PAGEUP, KEY_PREVIOUS or KEY_PREVIOUSSONG)");
  DeviceCaps no_tool = panelA();
  no_tool.codes[EV_ABS].reset(ABS_MT_TOOL_TYPE);
  EXPECT_EQ(synthError(no_tool, Protocol::MultitouchA, "0 down 0 0.1 0.1\n1 cancel 0 0.1 0.1\n"),
            "g.gesture:2: cancel needs ABS_MT_TOOL_TYPE up to MT_TOOL_PALM on the panel");
  EXPECT_EQ(platform::evdev::protocolProblem(panelA(), Protocol::MultitouchB),
            "protocol b needs ABS_MT_SLOT, ABS_MT_TRACKING_ID and ABS_MT_POSITION_X/Y");
  EXPECT_EQ(platform::evdev::protocolProblem(panelB(), Protocol::MultitouchA), "");
}

std::string scriptError(const char* text) {
  try {
    parseTouchScript(text, "s.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(EvdevTouchScript, KeyAndCancelLines) {
  const auto s = parseTouchScript("0 down 3 0.5 0.5 # a comment\n1 key forward\n2 cancel 3 0.5 0.5\n3 down 3 0 1\n",
                                  "s.txt");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[1].event.kind, TouchKind::KeyForward);
  EXPECT_EQ(s[2].event.kind, TouchKind::Cancel);
  EXPECT_EQ(s[2].event.slot, 3);
  EXPECT_EQ(s[3].line, 4);
  EXPECT_EQ(scriptError("1 key sideways\n"), "s.txt:1: expected 'T_MS key forward|back', got '1 key sideways'");
  EXPECT_EQ(scriptError("1 key forward now\n"), "s.txt:1: trailing garbage 'now'");
  EXPECT_EQ(scriptError("5 key back\n4 down 0 0 0\n"), "s.txt:2: time goes backwards: 4 ms after 5 ms");
  EXPECT_EQ(scriptError("0 cancel 0 0.5 0.5\n"), "s.txt:1: up on slot 0, which is not down");
  EXPECT_EQ(scriptError("x key back\n"),
            "s.txt:1: time must be a finite, non-negative number of milliseconds, got 'x'");
}

}  // namespace
}  // namespace folio::test
