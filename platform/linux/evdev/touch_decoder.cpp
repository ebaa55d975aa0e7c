// The evdev decoder (see touch_decoder.h for the rules it follows).
#include "platform/linux/evdev/touch_decoder.h"

#include <algorithm>
#include <bit>

namespace folio::platform::evdev {
namespace {

using input::TouchEvent;
using input::TouchKind;

constexpr int kTid = 0, kX = 1, kY = 2, kTool = 3, kPressure = 4, kDistance = 5;  // kMtAxes[6]: ABS_MT_TOUCH_MAJOR
// Protocol A: a contact that moved further than this (normalized, untransformed) between two
// frames is taken for a lift and a new touch.
constexpr double kMaxJump2 = 0.2 * 0.2;

int mtAxisIndex(unsigned code) {
  for (int i = 0; i < kMtAxisCount; ++i)
    if (kMtAxes[i] == code) return i;
  return -1;
}

}  // namespace

TouchDecoder::TouchDecoder(const DeviceCaps& caps, const PanelTransform& transform)
    : protocol_(protocolOf(caps)), transform_(transform) {
  const bool mt = protocol_ == Protocol::MultitouchA || protocol_ == Protocol::MultitouchB;
  const AbsInfo& x = caps.abs[mt ? ABS_MT_POSITION_X : ABS_X];
  const AbsInfo& y = caps.abs[mt ? ABS_MT_POSITION_Y : ABS_Y];
  ax_ = {double(x.minimum), double(x.maximum) - double(x.minimum)};
  ay_ = {double(y.minimum), double(y.maximum) - double(y.minimum)};
  has_mt_pressure_ = caps.has(EV_ABS, ABS_MT_PRESSURE);
  has_mt_distance_ = caps.has(EV_ABS, ABS_MT_DISTANCE);
  has_mt_major_ = caps.has(EV_ABS, ABS_MT_TOUCH_MAJOR);
  has_mt_tid_ = caps.has(EV_ABS, ABS_MT_TRACKING_ID);
  has_btn_touch_ = caps.has(EV_KEY, BTN_TOUCH);
  has_btn_left_ = caps.has(EV_KEY, BTN_LEFT);
  has_pressure_ = caps.has(EV_ABS, ABS_PRESSURE);
  for (int i = 0; i < kMtAxisCount; ++i) mt_has_[static_cast<std::size_t>(i)] = caps.has(EV_ABS, kMtAxes[i]);
  if (protocol_ == Protocol::MultitouchB) {
    num_slots_ = std::clamp(caps.abs[ABS_MT_SLOT].maximum + 1, 0, kMaxDeviceSlots);
    const std::int32_t s = caps.abs[ABS_MT_SLOT].value;
    cur_slot_ = s >= 0 && s < num_slots_ ? s : -1;
  }
}

double TouchDecoder::norm(std::int32_t v, const Axis& a) {
  if (!(a.range > 0.0)) return 0.5;
  const double n = (double(v) - a.min) / a.range;
  return n <= 0.0 ? 0.0 : n >= 1.0 ? 1.0 : n;
}

void TouchDecoder::normalize(std::int32_t rx, std::int32_t ry, float& x, float& y) const {
  double u = norm(rx, ax_), v = norm(ry, ay_);
  if (transform_.swap_xy) std::swap(u, v);
  if (transform_.invert_x) u = 1.0 - u;
  if (transform_.invert_y) v = 1.0 - v;
  x = std::clamp(static_cast<float>(u), 0.0f, 1.0f);
  y = std::clamp(static_cast<float>(v), 0.0f, 1.0f);
}

int TouchDecoder::alloc(int preferred) {
  if (preferred >= 0 && preferred < input::kTouchSlots && !(used_ >> preferred & 1u)) {
    used_ |= 1u << preferred;
    return preferred;
  }
  for (int i = 0; i < input::kTouchSlots; ++i) {
    if (!(used_ >> i & 1u)) {
      used_ |= 1u << i;
      return i;
    }
  }
  return -1;
}

int TouchDecoder::contactsDown() const { return std::popcount(used_); }

void TouchDecoder::push(TouchKind kind, int slot, float x, float y) {
  if (out_count_ >= static_cast<int>(out_.size())) return;  // cannot happen: sized for the worst frame
  TouchEvent& e = out_[static_cast<std::size_t>(out_count_++)];
  e.kind = kind;
  e.slot = slot;
  e.x = x;
  e.y = y;
}

double TouchDecoder::stamp(std::int64_t t_us) {
  double t = double(t_us - origin_us_) / 1000.0;
  if (any_time_ && !(t >= last_t_ms_)) t = last_t_ms_;  // backwards: clamped
  last_t_ms_ = t;
  any_time_ = true;
  return t;
}

void TouchDecoder::orderAndStamp(double t_ms) {
  // Stable insertion sort by (Up/Cancel, Move, Down, keys) then slot; at most ~56 events.
  for (int i = 1; i < out_count_; ++i) {
    const TouchEvent e = out_[static_cast<std::size_t>(i)];
    const int r = frameOrder(e.kind), s = r == 3 ? 0 : e.slot;
    int j = i - 1;
    while (j >= 0) {
      const TouchEvent& p = out_[static_cast<std::size_t>(j)];
      const int pr = frameOrder(p.kind), ps = pr == 3 ? 0 : p.slot;
      if (pr < r || (pr == r && ps <= s)) break;
      out_[static_cast<std::size_t>(j + 1)] = p;
      --j;
    }
    out_[static_cast<std::size_t>(j + 1)] = e;
  }
  for (int i = 0; i < out_count_; ++i) out_[static_cast<std::size_t>(i)].t_ms = t_ms;
}

void TouchDecoder::resetFrame() {
  frame_count_ = 0;
  cur_ = {};
  cur_any_ = false;
  frame_touched_ = false;
  frame_empty_ = true;
  touch_up_in_frame_ = false;
}

void TouchDecoder::setTrackingId(Slot& s, std::int32_t id) {
  if (id < 0) id = -1;
  const std::int32_t old = s.v[kTid];
  if (id == old) return;  // -1 -> -1 (a bug to drop) or N -> N (nothing new)
  if (old != -1 && !s.ended) {
    s.ended = true;  // N -> -1 or N -> M: the contact N ended
    s.ended_x = s.v[kX];
    s.ended_y = s.v[kY];
  }
  s.v[kTid] = id;
  s.palm = false;
}

std::span<const TouchEvent> TouchDecoder::feed(const RawEvent& e) {
  out_count_ = 0;
  if (dropping_) {
    if (e.type == EV_SYN && e.code == SYN_REPORT) {
      dropping_ = false;
      resync_pending_ = true;
      resetFrame();
    }
    return {};
  }
  switch (e.type) {
    case EV_SYN:
      if (e.code == SYN_REPORT) return frameEnd(e.t_us);
      if (e.code == SYN_MT_REPORT && protocol_ == Protocol::MultitouchA) {
        endAContact();
        frame_touched_ = true;
        frame_empty_ = false;
      } else if (e.code == SYN_DROPPED) {
        dropping_ = true;
        resetFrame();
      }
      return {};
    case EV_KEY: {
      frame_empty_ = false;
      const bool down = e.value != 0;
      if (e.code == BTN_TOUCH) {
        btn_touch_ = down;
        if (protocol_ == Protocol::MultitouchA) {
          frame_touched_ = true;
          if (!down) touch_up_in_frame_ = true;
        }
      } else if (e.code == BTN_LEFT) {
        btn_left_ = down;
      }
      const int dir = pageKeyDirection(e.code);
      if (dir != 0 && e.value == 1 && key_count_ < static_cast<int>(keys_.size()))
        keys_[static_cast<std::size_t>(key_count_++)] = static_cast<std::int8_t>(dir);
      if (e.code < KEY_CNT) key_state_[e.code] = down;
      return {};
    }
    case EV_ABS:
      frame_empty_ = false;
      if (e.code >= ABS_MT_SLOT && e.code <= ABS_MT_TOOL_Y) {
        if (protocol_ == Protocol::MultitouchB) {
          if (e.code == ABS_MT_SLOT) {
            cur_slot_ = e.value >= 0 && e.value < num_slots_ ? e.value : -1;
          } else if (cur_slot_ >= 0) {
            const int a = mtAxisIndex(e.code);
            Slot& s = slots_[static_cast<std::size_t>(cur_slot_)];
            if (a == kTid) setTrackingId(s, e.value);
            else if (a > 0) s.v[a] = e.value;
          }
        } else if (protocol_ == Protocol::MultitouchA) {
          frame_touched_ = true;
          cur_any_ = true;
          switch (e.code) {
            case ABS_MT_POSITION_X: cur_.x = e.value; cur_.has_x = true; break;
            case ABS_MT_POSITION_Y: cur_.y = e.value; cur_.has_y = true; break;
            case ABS_MT_TRACKING_ID: cur_.tid = e.value; cur_.has_tid = e.value >= 0; break;
            case ABS_MT_TOOL_TYPE: cur_.tool = e.value; break;
            case ABS_MT_PRESSURE: cur_.pressure = e.value; cur_.has_pressure = true; break;
            case ABS_MT_DISTANCE: cur_.distance = e.value; break;
            case ABS_MT_TOUCH_MAJOR: cur_.major = e.value; cur_.has_major = true; break;
            default: break;
          }
        }
      } else if (e.code == ABS_X) {
        st_.x = e.value;
      } else if (e.code == ABS_Y) {
        st_.y = e.value;
      } else if (e.code == ABS_PRESSURE) {
        st_.pressure = e.value;
      }
      return {};
    default:
      frame_empty_ = false;
      return {};
  }
}

void TouchDecoder::endAContact() {
  if (!cur_any_) return;  // an empty SYN_MT_REPORT: the "no contacts" marker
  if (cur_.has_x) last_ax_ = cur_.x;
  else cur_.x = last_ax_;
  if (cur_.has_y) last_ay_ = cur_.y;
  else cur_.y = last_ay_;
  if (frame_count_ < static_cast<int>(frame_.size())) frame_[static_cast<std::size_t>(frame_count_++)] = cur_;
  cur_ = {};
  cur_any_ = false;
}

std::span<const TouchEvent> TouchDecoder::frameEnd(std::int64_t t_us) {
  const double t = stamp(t_us);
  switch (protocol_) {
    case Protocol::MultitouchB: emitB(); break;
    case Protocol::MultitouchA: emitA(); break;
    case Protocol::Single: emitSingle(); break;
    case Protocol::None: break;
  }
  flushKeys();
  resetFrame();
  orderAndStamp(t);
  return {out_.data(), static_cast<std::size_t>(out_count_)};
}

bool TouchDecoder::slotContact(const Slot& s) const {
  if (s.v[kTid] == -1 || s.palm || s.v[kTool] == MT_TOOL_PALM) return false;
  if (has_mt_distance_ && s.v[kDistance] > 0) return false;  // hovering
  if (s.v[kTool] == MT_TOOL_PEN) return has_mt_pressure_ ? s.v[kPressure] > 0 : (!has_btn_touch_ || btn_touch_);
  return true;
}

void TouchDecoder::emitB() {
  for (int i = 0; i < num_slots_; ++i) {
    Slot& s = slots_[static_cast<std::size_t>(i)];
    if (s.ended) {
      if (s.out >= 0) {
        float x, y;
        normalize(s.ended_x, s.ended_y, x, y);
        push(TouchKind::Up, s.out, x, y);
        release(s.out);
        s.out = -1;
      }
      s.ended = false;
    }
    if (s.v[kTid] != -1 && s.v[kTool] == MT_TOOL_PALM && !s.palm) {
      s.palm = true;  // a palm from now until its id ends
      if (s.out >= 0) {
        push(TouchKind::Cancel, s.out, s.ox, s.oy);
        release(s.out);
        s.out = -1;
      }
    }
    if (s.out < 0) continue;
    float x, y;
    normalize(s.v[kX], s.v[kY], x, y);
    follow(s.out, s.ox, s.oy, slotContact(s), x, y);  // not touching: e.g. a pen lifted to hover
  }
  for (int i = 0; i < num_slots_; ++i) {
    Slot& s = slots_[static_cast<std::size_t>(i)];
    if (s.out >= 0 || !slotContact(s)) continue;
    const int o = alloc(i);
    if (o < 0) continue;  // more contacts than output slots: ignored until one lifts
    s.out = o;
    normalize(s.v[kX], s.v[kY], s.ox, s.oy);
    push(TouchKind::Down, o, s.ox, s.oy);
  }
}

bool TouchDecoder::aContact(const AContact& c) const {
  if (c.tool == MT_TOOL_PALM) return false;
  if (c.has_major && c.major == 0) return false;  // Kobo "phoenix" lifts this way
  if (has_mt_distance_ && c.distance > 0) return false;
  if (c.tool == MT_TOOL_PEN) return c.has_pressure ? c.pressure > 0 : (!has_btn_touch_ || btn_touch_);
  return true;
}

void TouchDecoder::emitA() {
  endAContact();  // a last contact without its SYN_MT_REPORT
  if (!frame_touched_ && !frame_empty_) return;  // only keys, MSC, ...: the contacts stay
  int n = touch_up_in_frame_ ? 0 : frame_count_;

  int live_match[input::kTouchSlots];
  int contact_match[kMaxDeviceSlots];
  double cnx[kMaxDeviceSlots], cny[kMaxDeviceSlots];
  for (int i = 0; i < live_count_; ++i) live_match[i] = -1;
  for (int c = 0; c < n; ++c) {
    contact_match[c] = -1;
    cnx[c] = norm(frame_[static_cast<std::size_t>(c)].x, ax_);
    cny[c] = norm(frame_[static_cast<std::size_t>(c)].y, ay_);
  }
  // By tracking id where the device sends one.
  for (int i = 0; i < live_count_; ++i) {
    if (live_[static_cast<std::size_t>(i)].tid < 0) continue;
    for (int c = 0; c < n; ++c) {
      if (contact_match[c] < 0 && frame_[static_cast<std::size_t>(c)].has_tid &&
          frame_[static_cast<std::size_t>(c)].tid == live_[static_cast<std::size_t>(i)].tid) {
        live_match[i] = c;
        contact_match[c] = i;
        break;
      }
    }
  }
  // Else by nearest position, closest pairs first.
  for (;;) {
    double best = kMaxJump2;
    int bi = -1, bc = -1;
    for (int i = 0; i < live_count_; ++i) {
      const ALive& l = live_[static_cast<std::size_t>(i)];
      if (live_match[i] >= 0 || l.tid >= 0) continue;
      for (int c = 0; c < n; ++c) {
        if (contact_match[c] >= 0 || frame_[static_cast<std::size_t>(c)].has_tid) continue;
        const double dx = cnx[c] - l.nx, dy = cny[c] - l.ny, d2 = dx * dx + dy * dy;
        if (d2 < best) {
          best = d2;
          bi = i;
          bc = c;
        }
      }
    }
    if (bi < 0) break;
    live_match[bi] = bc;
    contact_match[bc] = bi;
  }

  std::array<ALive, input::kTouchSlots> next{};
  int next_count = 0;
  for (int i = 0; i < live_count_; ++i) {
    ALive l = live_[static_cast<std::size_t>(i)];
    const int c = live_match[i];
    if (c < 0) {
      push(TouchKind::Up, l.out, l.ox, l.oy);
      release(l.out);
      continue;
    }
    const AContact& k = frame_[static_cast<std::size_t>(c)];
    float x, y;
    normalize(k.x, k.y, x, y);
    if (k.tool == MT_TOOL_PALM) {
      push(TouchKind::Cancel, l.out, l.ox, l.oy);
      release(l.out);
      continue;
    }
    if (!aContact(k)) {
      push(TouchKind::Up, l.out, x, y);
      release(l.out);
      continue;
    }
    if (x != l.ox || y != l.oy) push(TouchKind::Move, l.out, x, y);
    l.ox = x;
    l.oy = y;
    l.nx = cnx[c];
    l.ny = cny[c];
    next[static_cast<std::size_t>(next_count++)] = l;
  }
  for (int c = 0; c < n; ++c) {
    const AContact& k = frame_[static_cast<std::size_t>(c)];
    if (contact_match[c] >= 0 || !aContact(k) || next_count >= input::kTouchSlots) continue;
    const int o = alloc(k.has_tid ? k.tid % input::kTouchSlots : -1);
    if (o < 0) continue;
    ALive l;
    l.out = o;
    l.tid = k.has_tid ? k.tid : -1;
    normalize(k.x, k.y, l.ox, l.oy);
    l.nx = cnx[c];
    l.ny = cny[c];
    push(TouchKind::Down, o, l.ox, l.oy);
    next[static_cast<std::size_t>(next_count++)] = l;
  }
  live_ = next;
  live_count_ = next_count;
}

bool TouchDecoder::singleContact() const {
  if (has_btn_touch_ || has_btn_left_) return btn_touch_ || btn_left_;
  return has_pressure_ && st_.pressure > 0;
}

void TouchDecoder::emitSingle() {
  float x, y;
  normalize(st_.x, st_.y, x, y);
  const bool active = singleContact();
  if (st_.out >= 0) {
    follow(st_.out, st_.ox, st_.oy, active, x, y);
  } else if (active) {
    const int o = alloc(0);
    if (o < 0) return;
    st_.out = o;
    st_.ox = x;
    st_.oy = y;
    push(TouchKind::Down, o, x, y);
  }
}

void TouchDecoder::follow(int& out, float& ox, float& oy, bool touching, float x, float y) {
  if (!touching) {
    push(TouchKind::Up, out, x, y);
    release(out);
    out = -1;
  } else if (x != ox || y != oy) {
    push(TouchKind::Move, out, x, y);
    ox = x;
    oy = y;
  }
}

void TouchDecoder::flushKeys() {
  for (int i = 0; i < key_count_; ++i)
    push(keys_[static_cast<std::size_t>(i)] > 0 ? TouchKind::KeyForward : TouchKind::KeyBack, 0, 0.0f, 0.0f);
  key_count_ = 0;
}

std::span<const TouchEvent> TouchDecoder::resync(const DeviceState& state, std::int64_t t_us) {
  out_count_ = 0;
  dropping_ = false;
  resync_pending_ = false;
  resetFrame();
  if (protocol_ == Protocol::MultitouchB) {
    for (int i = 0; i < num_slots_; ++i) {
      Slot& s = slots_[static_cast<std::size_t>(i)];
      const auto value = [&](int a) { return state.slots[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)]; };
      // A contact that ended during the drop lifted where the kernel last saw it (its slot keeps
      // those values); one replaced by a new id lifted where we last saw it.
      const std::int32_t id = mt_has_[kTid] ? value(kTid) : s.v[kTid];
      const bool replaced = id >= 0 && s.v[kTid] >= 0 && id != s.v[kTid];
      if (replaced) setTrackingId(s, id);
      for (int a = 1; a < kMtAxisCount; ++a)
        if (mt_has_[static_cast<std::size_t>(a)]) s.v[a] = value(a);
      if (!replaced) setTrackingId(s, id);
    }
    const std::int32_t cs = state.abs[ABS_MT_SLOT];
    cur_slot_ = cs >= 0 && cs < num_slots_ ? cs : -1;
  }
  st_.x = state.abs[ABS_X];
  st_.y = state.abs[ABS_Y];
  st_.pressure = state.abs[ABS_PRESSURE];
  btn_touch_ = has_btn_touch_ && state.keys[BTN_TOUCH];
  btn_left_ = has_btn_left_ && state.keys[BTN_LEFT];
  if (protocol_ == Protocol::MultitouchA) {
    // The kernel keeps no contact set for protocol A: the next frame brings it. Only "nothing
    // touches any more" is known now.
    frame_empty_ = false;
    if (has_btn_touch_ && !btn_touch_) {
      frame_touched_ = true;
      touch_up_in_frame_ = true;
    }
  }
  for (unsigned code : {KEY_PAGEDOWN, KEY_PAGEUP, KEY_NEXT, KEY_PREVIOUS, KEY_NEXTSONG, KEY_PREVIOUSSONG}) {
    if (state.keys[code] && !key_state_[code] && key_count_ < static_cast<int>(keys_.size()))
      keys_[static_cast<std::size_t>(key_count_++)] = static_cast<std::int8_t>(pageKeyDirection(code));
  }
  key_state_ = state.keys;
  return frameEnd(t_us);
}

std::span<const TouchEvent> TouchDecoder::cancelAll(std::int64_t t_us) {
  out_count_ = 0;
  for (Slot& s : slots_) {
    if (s.out >= 0) push(TouchKind::Cancel, s.out, s.ox, s.oy);
    s = Slot{};
  }
  for (int i = 0; i < live_count_; ++i) {
    const ALive& l = live_[static_cast<std::size_t>(i)];
    push(TouchKind::Cancel, l.out, l.ox, l.oy);
  }
  live_count_ = 0;
  if (st_.out >= 0) push(TouchKind::Cancel, st_.out, st_.ox, st_.oy);
  st_ = Single{};
  used_ = 0;
  key_count_ = 0;
  key_state_.reset();
  btn_touch_ = btn_left_ = false;
  dropping_ = resync_pending_ = false;
  resetFrame();
  orderAndStamp(stamp(t_us));
  return {out_.data(), static_cast<std::size_t>(out_count_)};
}

}  // namespace folio::platform::evdev
