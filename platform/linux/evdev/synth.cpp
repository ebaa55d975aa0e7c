// folio-touch synth: touch events -> evemu recording (see synth.h).
#include "platform/linux/evdev/synth.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "platform/linux/evdev/evemu.h"
#include "platform/linux/evdev/touch_decoder.h"

namespace folio::platform::evdev {
namespace {

using input::TouchEvent;
using input::TouchKind;

bool isKey(TouchKind k) { return k == TouchKind::KeyForward || k == TouchKind::KeyBack; }

std::int32_t toRaw(double n, const AbsInfo& a) {
  if (a.maximum <= a.minimum) return a.minimum;
  const double v = double(a.minimum) + n * (double(a.maximum) - double(a.minimum));
  return static_cast<std::int32_t>(std::clamp(std::llround(v), (long long)a.minimum, (long long)a.maximum));
}

// The description the recording carries: the panel's, without the axes that would make the
// decoder read another protocol.
DeviceCaps forProtocol(DeviceCaps caps, Protocol p) {
  if (p == Protocol::MultitouchA) caps.codes[EV_ABS].reset(ABS_MT_SLOT);
  if (p == Protocol::Single)
    for (unsigned code = ABS_MT_SLOT; code <= ABS_MT_TOOL_Y; ++code) caps.codes[EV_ABS].reset(code);
  return caps;
}

class Writer {
 public:
  Writer(const DeviceCaps& caps, Protocol protocol, const PanelTransform& transform, const std::string& source)
      : caps_(forProtocol(caps, protocol)), protocol_(protocol), transform_(transform), source_(source) {
    const bool mt = protocol_ != Protocol::Single;
    xaxis_ = mt ? ABS_MT_POSITION_X : ABS_X;
    yaxis_ = mt ? ABS_MT_POSITION_Y : ABS_Y;
    num_slots_ = protocol_ == Protocol::MultitouchB
                     ? std::clamp(caps_.abs[ABS_MT_SLOT].maximum + 1, 0, kMaxDeviceSlots)
                     : input::kTouchSlots;
    const std::int32_t s = caps_.abs[ABS_MT_SLOT].value;
    cur_slot_ = s >= 0 && s < num_slots_ ? s : -1;
    const std::int32_t tmax = caps_.abs[ABS_MT_TRACKING_ID].maximum;
    tid_mod_ = tmax > 0 ? std::int64_t(tmax) + 1 : 65536;
    for (unsigned code : {KEY_PAGEDOWN, KEY_NEXT, KEY_NEXTSONG})
      if (!key_forward_ && caps_.has(EV_KEY, code)) key_forward_ = code;
    for (unsigned code : {KEY_PAGEUP, KEY_PREVIOUS, KEY_PREVIOUSSONG})
      if (!key_back_ && caps_.has(EV_KEY, code)) key_back_ = code;
  }

  std::string run(const std::vector<ScriptEvent>& events) {
    out_ = evemuDescription(caps_);
    out_ += "################################\n#      Waiting for events      #\n################################\n";
    if (!events.empty() && micros(events.front().event.t_ms) > 0) {
      t_us_ = 0;
      syn();
    }
    std::vector<ScriptEvent> frame;
    for (const ScriptEvent& e : events) {
      check(e);
      if (!frame.empty() && !joins(frame, e)) {
        write(frame);
        frame.clear();
      }
      frame.push_back(e);
    }
    if (!frame.empty()) write(frame);
    return out_;
  }

 private:
  struct Slot {
    bool down = false;
    std::int32_t x = 0, y = 0;  // raw, as the kernel last reported them
    std::int32_t tool = MT_TOOL_FINGER;
    bool cancel_now = false;  // protocol A: reported once more, as a palm
  };

  [[noreturn]] void fail(const ScriptEvent& e, const std::string& what) const {
    throw InputError(source_, e.line, what);
  }

  static std::int64_t micros(double t_ms) { return std::llround(t_ms * 1000.0); }

  void check(const ScriptEvent& e) {
    const TouchEvent& t = e.event;
    if (isKey(t.kind)) {
      if (!(t.kind == TouchKind::KeyForward ? key_forward_ : key_back_))
        fail(e, std::string("the panel has no page key ") +
                    (t.kind == TouchKind::KeyForward ? "forward (KEY_PAGEDOWN, KEY_NEXT or KEY_NEXTSONG)"
                                                     : "back (KEY_PAGEUP, KEY_PREVIOUS or KEY_PREVIOUSSONG)"));
      return;
    }
    if (t.slot >= num_slots_)
      fail(e, "slot " + std::to_string(t.slot) + " is beyond the panel's " + std::to_string(num_slots_) +
                  " slots (ABS_MT_SLOT max " + std::to_string(caps_.abs[ABS_MT_SLOT].maximum) + ")");
    if (t.kind == TouchKind::Cancel) {
      if (protocol_ == Protocol::Single)
        fail(e, "cancel needs a multitouch panel (protocol a or b) with ABS_MT_TOOL_TYPE");
      if (!caps_.has(EV_ABS, ABS_MT_TOOL_TYPE) || caps_.abs[ABS_MT_TOOL_TYPE].maximum < MT_TOOL_PALM)
        fail(e, "cancel needs ABS_MT_TOOL_TYPE up to MT_TOOL_PALM on the panel");
    }
    if (protocol_ == Protocol::Single && t.kind == TouchKind::Down && single_down_ >= 0)
      fail(e, "protocol single has one contact: slot " + std::to_string(t.slot) + " goes down while slot " +
                  std::to_string(single_down_) + " is down");
    if (protocol_ == Protocol::Single) {
      if (t.kind == TouchKind::Down) single_down_ = t.slot;
      if (t.kind == TouchKind::Up) single_down_ = -1;
    }
  }

  bool joins(const std::vector<ScriptEvent>& frame, const ScriptEvent& e) const {
    const TouchEvent& last = frame.back().event;
    const TouchEvent& t = e.event;
    if (micros(t.t_ms) != micros(last.t_ms) || isKey(t.kind) || isKey(last.kind)) return false;
    if (protocol_ == Protocol::Single) return false;
    const int r = frameOrder(t.kind), lr = frameOrder(last.kind);
    if (!(lr < r || (lr == r && last.slot < t.slot))) return false;
    for (const ScriptEvent& f : frame) {
      if (f.event.slot != t.slot) continue;
      if (protocol_ == Protocol::MultitouchA) return false;   // a contact once per frame
      if (f.event.kind == TouchKind::Cancel) return false;     // its palm must end first
    }
    return true;
  }

  void raw(const TouchEvent& t, std::int32_t& rx, std::int32_t& ry) const {
    double u = t.x, v = t.y;  // the decoder's transform, undone: invert back, then swap back
    if (transform_.invert_x) u = 1.0 - u;
    if (transform_.invert_y) v = 1.0 - v;
    if (transform_.swap_xy) std::swap(u, v);
    rx = toRaw(u, caps_.abs[xaxis_]);
    ry = toRaw(v, caps_.abs[yaxis_]);
  }

  void emit(unsigned type, unsigned code, std::int32_t value) {
    RawEvent e;
    e.t_us = t_us_;
    e.type = static_cast<std::uint16_t>(type);
    e.code = static_cast<std::uint16_t>(code);
    e.value = value;
    appendEvemuEvent(out_, e);
    ++pending_;
  }
  void syn() {
    emit(EV_SYN, SYN_REPORT, 0);
    pending_ = 0;
  }
  void emitAbs(unsigned code, std::int32_t value, std::int32_t& current) {
    if (value == current) return;
    current = value;
    emit(EV_ABS, code, value);
  }
  void selectSlot(int s) {
    if (cur_slot_ == s) return;
    cur_slot_ = s;
    emit(EV_ABS, ABS_MT_SLOT, s);
  }

  // BTN_TOUCH while anything touches (`palm`: a palm reported in this frame does too), and
  // ABS_X/ABS_Y of the lowest slot down.
  void pointerEmulation(bool palm = false) {
    int lowest = -1;
    for (int s = 0; s < input::kTouchSlots && lowest < 0; ++s)
      if (slots_[static_cast<std::size_t>(s)].down) lowest = s;
    const bool touching = lowest >= 0 || palm;
    if (caps_.has(EV_KEY, BTN_TOUCH) && touching != btn_touch_) {
      btn_touch_ = touching;
      emit(EV_KEY, BTN_TOUCH, touching);
    }
    if (lowest >= 0 && caps_.has(EV_ABS, ABS_X) && caps_.has(EV_ABS, ABS_Y)) {
      const Slot& s = slots_[static_cast<std::size_t>(lowest)];
      emitAbs(ABS_X, s.x, st_x_);
      emitAbs(ABS_Y, s.y, st_y_);
    }
  }

  void write(const std::vector<ScriptEvent>& frame) {
    t_us_ = micros(frame.front().event.t_ms);
    const TouchEvent& first = frame.front().event;
    if (isKey(first.kind)) {
      const unsigned code = first.kind == TouchKind::KeyForward ? key_forward_ : key_back_;
      emit(EV_KEY, code, 1);
      syn();
      emit(EV_KEY, code, 0);
      syn();
      return;
    }
    switch (protocol_) {
      case Protocol::MultitouchB: writeB(frame); break;
      case Protocol::MultitouchA: writeA(frame); break;
      default: writeSingle(first); break;
    }
  }

  void writeB(const std::vector<ScriptEvent>& frame) {
    int palms[input::kTouchSlots];
    int palm_count = 0;
    for (const ScriptEvent& f : frame) {
      const TouchEvent& t = f.event;
      Slot& s = slots_[static_cast<std::size_t>(t.slot)];
      std::int32_t rx, ry;
      raw(t, rx, ry);
      switch (t.kind) {
        case TouchKind::Down:
          selectSlot(t.slot);
          if (caps_.has(EV_ABS, ABS_MT_TOOL_TYPE) && s.tool != MT_TOOL_FINGER) {
            s.tool = MT_TOOL_FINGER;
            emit(EV_ABS, ABS_MT_TOOL_TYPE, MT_TOOL_FINGER);
          }
          emit(EV_ABS, ABS_MT_TRACKING_ID, static_cast<std::int32_t>(next_tid_));
          next_tid_ = (next_tid_ + 1) % tid_mod_;
          emitAbs(ABS_MT_POSITION_X, rx, s.x);
          emitAbs(ABS_MT_POSITION_Y, ry, s.y);
          s.down = true;
          break;
        case TouchKind::Move:
        case TouchKind::Up:
          if (rx != s.x || ry != s.y || t.kind == TouchKind::Up) selectSlot(t.slot);
          emitAbs(ABS_MT_POSITION_X, rx, s.x);
          emitAbs(ABS_MT_POSITION_Y, ry, s.y);
          if (t.kind == TouchKind::Up) {
            emit(EV_ABS, ABS_MT_TRACKING_ID, -1);
            s.down = false;
          }
          break;
        case TouchKind::Cancel:
          selectSlot(t.slot);
          s.tool = MT_TOOL_PALM;
          emit(EV_ABS, ABS_MT_TOOL_TYPE, MT_TOOL_PALM);
          s.down = false;
          palms[palm_count++] = t.slot;
          break;
        default: break;
      }
    }
    pointerEmulation();
    if (pending_ > 0) syn();
    for (int i = 0; i < palm_count; ++i) {  // the palms lift
      selectSlot(palms[i]);
      emit(EV_ABS, ABS_MT_TRACKING_ID, -1);
    }
    if (palm_count > 0) syn();
  }

  void writeA(const std::vector<ScriptEvent>& frame) {
    for (const ScriptEvent& f : frame) {
      const TouchEvent& t = f.event;
      Slot& s = slots_[static_cast<std::size_t>(t.slot)];
      std::int32_t rx, ry;
      raw(t, rx, ry);
      if (t.kind == TouchKind::Down || t.kind == TouchKind::Move) {
        s.x = rx;
        s.y = ry;
      }
      if (t.kind == TouchKind::Down) s.down = true;
      if (t.kind == TouchKind::Up) s.down = false;
      if (t.kind == TouchKind::Cancel) {
        s.down = false;
        s.cancel_now = true;
      }
    }
    bool any = false, palm = false;
    for (int i = 0; i < input::kTouchSlots; ++i) {
      Slot& s = slots_[static_cast<std::size_t>(i)];
      if (!s.down && !s.cancel_now) continue;
      palm = palm || s.cancel_now;
      if (caps_.has(EV_ABS, ABS_MT_TRACKING_ID)) emit(EV_ABS, ABS_MT_TRACKING_ID, i);
      emit(EV_ABS, ABS_MT_POSITION_X, s.x);
      emit(EV_ABS, ABS_MT_POSITION_Y, s.y);
      if (s.cancel_now) emit(EV_ABS, ABS_MT_TOOL_TYPE, MT_TOOL_PALM);
      emit(EV_SYN, SYN_MT_REPORT, 0);
      s.cancel_now = false;
      any = true;
    }
    if (!any) emit(EV_SYN, SYN_MT_REPORT, 0);  // the empty frame: nothing touches
    pointerEmulation(palm);
    syn();
  }

  void writeSingle(const TouchEvent& t) {
    Slot& s = slots_[0];
    std::int32_t rx, ry;
    raw(t, rx, ry);
    emitAbs(ABS_X, rx, s.x);
    emitAbs(ABS_Y, ry, s.y);
    if (t.kind == TouchKind::Down || t.kind == TouchKind::Up) {
      const bool down = t.kind == TouchKind::Down;
      if (caps_.has(EV_KEY, BTN_TOUCH)) emit(EV_KEY, BTN_TOUCH, down);
      else if (caps_.has(EV_KEY, BTN_LEFT)) emit(EV_KEY, BTN_LEFT, down);
      else emit(EV_ABS, ABS_PRESSURE, down ? std::max(1, caps_.abs[ABS_PRESSURE].maximum / 2) : 0);
    }
    if (pending_ > 0) syn();
  }

  DeviceCaps caps_;
  Protocol protocol_;
  PanelTransform transform_;
  const std::string& source_;
  unsigned xaxis_ = ABS_X, yaxis_ = ABS_Y;
  int num_slots_ = 0;
  int cur_slot_ = 0;
  std::int64_t tid_mod_ = 65536, next_tid_ = 1;
  unsigned key_forward_ = 0, key_back_ = 0;
  std::array<Slot, kMaxDeviceSlots> slots_{};
  bool btn_touch_ = false;
  std::int32_t st_x_ = 0, st_y_ = 0;
  int single_down_ = -1;
  std::int64_t t_us_ = 0;
  int pending_ = 0;
  std::string out_;
};

}  // namespace

DeviceCaps rangePanel(int xmax, int ymax, Protocol protocol) {
  DeviceCaps c;
  c.name = std::string("folio-touch synth (protocol ") + protocolName(protocol) + ")";
  c.bustype = BUS_VIRTUAL;
  c.props.set(INPUT_PROP_DIRECT);
  for (unsigned code : {SYN_REPORT, SYN_CONFIG, SYN_DROPPED}) c.set(EV_SYN, code);
  for (unsigned code : {unsigned(BTN_TOUCH), unsigned(KEY_PAGEUP), unsigned(KEY_PAGEDOWN)}) c.set(EV_KEY, code);
  const auto axis = [&](unsigned code, int min, int max) {
    c.set(EV_ABS, code);
    c.abs[code].minimum = min;
    c.abs[code].maximum = max;
  };
  axis(ABS_X, 0, xmax);
  axis(ABS_Y, 0, ymax);
  if (protocol == Protocol::MultitouchA || protocol == Protocol::MultitouchB) {
    if (protocol == Protocol::MultitouchB) axis(ABS_MT_SLOT, 0, input::kTouchSlots - 1);
    axis(ABS_MT_POSITION_X, 0, xmax);
    axis(ABS_MT_POSITION_Y, 0, ymax);
    axis(ABS_MT_TOOL_TYPE, 0, MT_TOOL_PALM);
    axis(ABS_MT_TRACKING_ID, 0, 65535);
  }
  return c;
}

std::string protocolProblem(const DeviceCaps& c, Protocol p) {
  const bool mt = c.has(EV_ABS, ABS_MT_POSITION_X) && c.has(EV_ABS, ABS_MT_POSITION_Y);
  switch (p) {
    case Protocol::MultitouchB:
      if (!mt || !c.has(EV_ABS, ABS_MT_SLOT) || !c.has(EV_ABS, ABS_MT_TRACKING_ID))
        return "protocol b needs ABS_MT_SLOT, ABS_MT_TRACKING_ID and ABS_MT_POSITION_X/Y";
      return "";
    case Protocol::MultitouchA:
      if (!mt) return "protocol a needs ABS_MT_POSITION_X/Y";
      return "";
    case Protocol::Single:
      if (!c.has(EV_ABS, ABS_X) || !c.has(EV_ABS, ABS_Y) ||
          !(c.has(EV_KEY, BTN_TOUCH) || c.has(EV_KEY, BTN_LEFT) || c.has(EV_ABS, ABS_PRESSURE)))
        return "protocol single needs ABS_X/ABS_Y and BTN_TOUCH, BTN_LEFT or ABS_PRESSURE";
      return "";
    case Protocol::None: break;
  }
  return "no touch protocol";
}

std::string synthesize(const DeviceCaps& caps, Protocol protocol, const PanelTransform& transform,
                       const std::vector<ScriptEvent>& events, const std::string& source) {
  Writer w(caps, protocol, transform, source);
  return w.run(events);
}

}  // namespace folio::platform::evdev
