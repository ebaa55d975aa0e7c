// libFuzzer target for the evdev path: the evemu reader and the decoder behind it.
//   Text input: an evemu recording, decoded as folio-touch decode does (the panel transform
//   from the input's length); it either decodes or throws folio::InputError naming the source.
//   Input starting with 0xFE: a raw event stream for one of a few fixed panels, straight into
//   the decoder, with resyncs (a random device state) and cancels (ENODEV) mixed in.
// Either way every decoded event must be finite, inside [0, 1], in time order, and keep the slot
// promises (a Down only on a free slot; Move/Up/Cancel only on a slot that is down).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "core/error.h"
#include "platform/linux/evdev/recording.h"
#include "platform/linux/evdev/touch_decoder.h"

namespace {

using folio::input::TouchEvent;
using folio::input::TouchKind;
using namespace folio::platform::evdev;

void check(bool ok) {
  if (!ok) std::abort();
}

struct Checker {
  bool down[folio::input::kTouchSlots] = {};
  double t = -1e300;
  void operator()(const TouchEvent& e) {
    check(std::isfinite(e.t_ms) && e.t_ms >= t);
    t = e.t_ms;
    check(std::isfinite(e.x) && e.x >= 0.0f && e.x <= 1.0f && std::isfinite(e.y) && e.y >= 0.0f && e.y <= 1.0f);
    if (e.kind == TouchKind::KeyForward || e.kind == TouchKind::KeyBack) return;
    check(e.slot >= 0 && e.slot < folio::input::kTouchSlots);
    if (e.kind == TouchKind::Down) {
      check(!down[e.slot]);
      down[e.slot] = true;
    } else {
      check(down[e.slot]);
      if (e.kind != TouchKind::Move) down[e.slot] = false;
    }
  }
};

void axis(DeviceCaps& c, unsigned code, int min, int max) {
  c.set(EV_ABS, code);
  c.abs[code].minimum = min;
  c.abs[code].maximum = max;
}

DeviceCaps panel(std::uint8_t kind) {
  DeviceCaps c;
  c.set(EV_KEY, BTN_TOUCH);
  for (unsigned k : {KEY_PAGEDOWN, KEY_PAGEUP, KEY_NEXT, KEY_PREVIOUSSONG}) c.set(EV_KEY, k);
  const int max = (kind & 0x10) ? 0x7fffffff : 1023;
  const int min = (kind & 0x20) ? -max - 1 : 0;
  axis(c, ABS_X, min, max);
  axis(c, ABS_Y, (kind & 0x40) ? 5 : 0, (kind & 0x40) ? 5 : 767);  // min == max
  switch (kind % 5) {
    case 0:  // protocol B, pens, palms, hover
    case 1:
      axis(c, ABS_MT_SLOT, 0, (kind % 5) ? 63 : 9);
      axis(c, ABS_MT_TRACKING_ID, 0, 65535);
      axis(c, ABS_MT_POSITION_X, min, max);
      axis(c, ABS_MT_POSITION_Y, 0, 767);
      axis(c, ABS_MT_TOOL_TYPE, 0, 2);
      axis(c, ABS_MT_PRESSURE, 0, 255);
      axis(c, ABS_MT_DISTANCE, 0, 3);
      break;
    case 2:  // protocol A, with tracking ids and touch major
      axis(c, ABS_MT_TRACKING_ID, 0, 65535);
      [[fallthrough]];
    case 3:  // protocol A
      axis(c, ABS_MT_POSITION_X, min, max);
      axis(c, ABS_MT_POSITION_Y, 0, 767);
      axis(c, ABS_MT_TOUCH_MAJOR, 0, 255);
      axis(c, ABS_MT_TOOL_TYPE, 0, 2);
      break;
    default:  // single touch: pen or absolute pointer
      c.set(EV_KEY, BTN_TOOL_PEN);
      c.set(EV_KEY, BTN_LEFT);
      axis(c, ABS_PRESSURE, 0, 2047);
      break;
  }
  return c;
}

constexpr unsigned kKeys[] = {BTN_TOUCH, BTN_LEFT, BTN_TOOL_PEN, KEY_PAGEDOWN, KEY_PAGEUP, KEY_NEXT, KEY_PREVIOUSSONG, KEY_A};
constexpr unsigned kAbs[] = {ABS_MT_SLOT,     ABS_MT_TRACKING_ID, ABS_MT_POSITION_X, ABS_MT_POSITION_Y,
                             ABS_MT_TOOL_TYPE, ABS_MT_PRESSURE,   ABS_MT_DISTANCE,   ABS_MT_TOUCH_MAJOR,
                             ABS_X,           ABS_Y,              ABS_PRESSURE,      ABS_MT_ORIENTATION};

void binary(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return;
  folio::platform::PanelTransform t;
  t.swap_xy = data[1] & 0x80;
  t.invert_x = data[1] & 0x08;
  t.invert_y = data[1] & 0x04;
  TouchDecoder d(panel(data[1]), t);
  Checker ok;
  std::int64_t time = 0;
  for (std::size_t i = 2; i + 8 <= size; i += 8) {
    const std::uint8_t* r = data + i;
    std::int32_t value;
    std::memcpy(&value, r + 2, sizeof value);
    if ((r[6] & 0xc0) == 0xc0) value = static_cast<std::int8_t>(r[6]);  // small values matter most
    time += static_cast<std::int64_t>(r[7]) * 1000 - ((r[0] & 0x80) ? 300'000 : 0);  // sometimes backwards
    RawEvent e;
    e.t_us = time;
    std::span<const TouchEvent> out;
    switch (r[0] & 7) {
      case 0:
      case 1:
        e.type = EV_SYN;
        e.code = r[1] % 4 == 3 ? SYN_DROPPED : r[1] % 4 == 2 ? SYN_MT_REPORT : SYN_REPORT;
        out = d.feed(e);
        break;
      case 2:
        e.type = EV_KEY;
        e.code = static_cast<std::uint16_t>(kKeys[r[1] % 8]);
        e.value = value & 3;
        out = d.feed(e);
        break;
      case 3:
      case 4:
        e.type = EV_ABS;
        e.code = static_cast<std::uint16_t>(kAbs[r[1] % 12]);
        e.value = value;
        out = d.feed(e);
        break;
      case 5: {  // the state after a SYN_DROPPED, or at open
        DeviceState s;
        for (auto& a : s.slots) a.fill(value);
        s.slots[0][r[1] % kMaxDeviceSlots] = -1;
        s.abs[ABS_MT_SLOT] = r[1];
        s.abs[ABS_X] = value;
        s.keys[BTN_TOUCH] = r[1] & 1;
        s.keys[KEY_PAGEDOWN] = r[1] & 2;
        out = d.resync(s, time);
        break;
      }
      case 6:
        out = d.cancelAll(time);
        break;
      default:
        e.type = EV_MSC;
        e.code = MSC_TIMESTAMP;
        out = d.feed(e);
        break;
    }
    d.takeResync();
    for (const TouchEvent& o : out) ok(o);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 0 && data[0] == 0xFE) {
    binary(data, size);
    return 0;
  }
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  folio::platform::PanelTransform t;
  t.swap_xy = size & 1;
  t.invert_x = size & 2;
  t.invert_y = size & 4;
  try {
    const DecodedRecording r = decodeRecording(text, "fuzz.evemu", t);
    Checker ok;
    for (const TouchEvent& e : r.events) ok(e);
  } catch (const folio::InputError& e) {
    check(std::string_view(e.what()).starts_with("fuzz.evemu:"));
  }
  return 0;
}
