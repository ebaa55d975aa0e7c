#pragma once
// Panels and event sequences for the evdev tests, and the decoded events as text (one
// folio-touch script line each), so expectations read like decode's output.
#include <linux/input.h>

#include <string>
#include <vector>

#include "platform/linux/evdev/evdev_types.h"
#include "platform/linux/evdev/touch_decoder.h"
#include "platform/linux/evdev/touch_script.h"

namespace folio::test {

using platform::PanelTransform;
using platform::evdev::DeviceCaps;
using platform::evdev::RawEvent;
using platform::evdev::TouchDecoder;

inline void axis(DeviceCaps& c, unsigned code, int min, int max) {
  c.set(EV_ABS, code);
  c.abs[code].minimum = min;
  c.abs[code].maximum = max;
}

inline DeviceCaps basePanel(const char* name) {
  DeviceCaps c;
  c.name = name;
  c.props.set(INPUT_PROP_DIRECT);
  for (unsigned code : {SYN_REPORT, SYN_CONFIG, SYN_DROPPED}) c.set(EV_SYN, code);
  return c;
}

// Protocol B: slots 0..slots-1, axes 0..xmax / 0..ymax, tool type, pointer emulation.
inline DeviceCaps panelB(int slots = 10, int xmax = 1000, int ymax = 1000) {
  DeviceCaps c = basePanel("test panel B");
  c.set(EV_KEY, BTN_TOUCH);
  axis(c, ABS_X, 0, xmax);
  axis(c, ABS_Y, 0, ymax);
  axis(c, ABS_MT_SLOT, 0, slots - 1);
  axis(c, ABS_MT_POSITION_X, 0, xmax);
  axis(c, ABS_MT_POSITION_Y, 0, ymax);
  axis(c, ABS_MT_TOOL_TYPE, 0, MT_TOOL_MAX);
  axis(c, ABS_MT_TRACKING_ID, 0, 65535);
  return c;
}

inline DeviceCaps panelA(bool tracking_ids = false) {
  DeviceCaps c = basePanel("test panel A");
  c.set(EV_KEY, BTN_TOUCH);
  axis(c, ABS_X, 0, 1000);
  axis(c, ABS_Y, 0, 1000);
  axis(c, ABS_MT_POSITION_X, 0, 1000);
  axis(c, ABS_MT_POSITION_Y, 0, 1000);
  axis(c, ABS_MT_TOUCH_MAJOR, 0, 255);
  axis(c, ABS_MT_TOOL_TYPE, 0, MT_TOOL_MAX);
  if (tracking_ids) axis(c, ABS_MT_TRACKING_ID, 0, 65535);
  return c;
}

inline DeviceCaps panelSingle(unsigned button = BTN_TOUCH) {
  DeviceCaps c = basePanel("test panel single");
  c.set(EV_KEY, button);
  axis(c, ABS_X, 0, 1000);
  axis(c, ABS_Y, 0, 1000);
  return c;
}

inline DeviceCaps pageKeys() {
  DeviceCaps c = basePanel("test page keys");
  c.props.reset();
  for (unsigned code : {KEY_PAGEUP, KEY_PAGEDOWN, KEY_NEXT, KEY_PREVIOUS, KEY_NEXTSONG, KEY_PREVIOUSSONG, KEY_POWER})
    c.set(EV_KEY, code);
  return c;
}

// Raw events, timestamps in ms.
struct Events {
  std::vector<RawEvent> ev;
  std::int64_t t_us = 0;
  Events& at(double ms) {
    t_us = static_cast<std::int64_t>(ms * 1000.0);
    return *this;
  }
  Events& raw(unsigned type, unsigned code, int value) {
    ev.push_back({t_us, static_cast<std::uint16_t>(type), static_cast<std::uint16_t>(code), value});
    return *this;
  }
  Events& abs(unsigned code, int v) { return raw(EV_ABS, code, v); }
  Events& key(unsigned code, int v) { return raw(EV_KEY, code, v); }
  Events& slot(int s) { return abs(ABS_MT_SLOT, s); }
  Events& tid(int id) { return abs(ABS_MT_TRACKING_ID, id); }
  Events& xy(int x, int y) { return abs(ABS_MT_POSITION_X, x).abs(ABS_MT_POSITION_Y, y); }
  Events& st(int x, int y) { return abs(ABS_X, x).abs(ABS_Y, y); }
  Events& mt() { return raw(EV_SYN, SYN_MT_REPORT, 0); }
  Events& syn() { return raw(EV_SYN, SYN_REPORT, 0); }
  Events& dropped() { return raw(EV_SYN, SYN_DROPPED, 0); }
};

inline std::string text(const std::vector<input::TouchEvent>& events) {
  std::string s;
  for (const input::TouchEvent& e : events) s += platform::evdev::formatTouchEvent(e);
  return s;
}

// Feeds every event through a decoder for `caps`: the decoded events as script lines.
inline std::string decode(const DeviceCaps& caps, const Events& events, const PanelTransform& t = {}) {
  TouchDecoder d(caps, t);
  std::vector<input::TouchEvent> out;
  for (const RawEvent& e : events.ev)
    for (const input::TouchEvent& o : d.feed(e)) out.push_back(o);
  return text(out);
}

}  // namespace folio::test
