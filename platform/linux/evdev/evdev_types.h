#pragma once
// What the evdev decoder knows of a device and its events, whether they come from an evemu
// recording or a live /dev/input/event* node: the device's description (what EVIOCGBIT,
// EVIOCGABS, EVIOCGPROP, EVIOCGNAME and EVIOCGID report), its state (EVIOCGKEY, EVIOCGABS,
// EVIOCGMTSLOTS, for the resync after SYN_DROPPED) and one raw event. Plain fixed-size values.
#include <linux/input.h>

#include <array>
#include <bitset>
#include <cstdint>
#include <string>

namespace folio::platform::evdev {

// One struct input_event, with its timestamp in microseconds (whatever clock the source used).
struct RawEvent {
  std::int64_t t_us = 0;
  std::uint16_t type = 0;
  std::uint16_t code = 0;
  std::int32_t value = 0;
};

struct AbsInfo {
  std::int32_t value = 0;  // the current value (evemu: the "# Value" comment of the description)
  std::int32_t minimum = 0;
  std::int32_t maximum = 0;
  std::int32_t fuzz = 0;
  std::int32_t flat = 0;
  std::int32_t resolution = 0;
};

struct DeviceCaps {
  std::string name;
  std::uint16_t bustype = 0, vendor = 0, product = 0, version = 0;
  std::bitset<INPUT_PROP_CNT> props;
  std::array<std::bitset<KEY_CNT>, EV_CNT> codes;  // codes[type][code]; KEY_CNT is the largest
  std::array<AbsInfo, ABS_CNT> abs{};

  bool has(unsigned type, unsigned code) const {
    return type < EV_CNT && code < KEY_CNT && codes[type].test(code);
  }
  bool hasType(unsigned type) const { return type < EV_CNT && codes[type].any(); }
  void set(unsigned type, unsigned code) {
    if (type < EV_CNT && code < KEY_CNT) codes[type].set(code);
  }
};

// The device slots the decoder tracks (ABS_MT_SLOT 0..kMaxDeviceSlots-1; higher ones ignored).
constexpr int kMaxDeviceSlots = 64;

// The per-slot axes the decoder follows, in this order in DeviceState::slots.
constexpr std::array<std::uint16_t, 7> kMtAxes = {ABS_MT_TRACKING_ID, ABS_MT_POSITION_X,
                                                  ABS_MT_POSITION_Y,  ABS_MT_TOOL_TYPE,
                                                  ABS_MT_PRESSURE,    ABS_MT_DISTANCE,
                                                  ABS_MT_TOUCH_MAJOR};
constexpr int kMtAxisCount = static_cast<int>(kMtAxes.size());

// The device's state as the kernel reports it on request: EVIOCGKEY, EVIOCGABS(code).value
// (abs[ABS_MT_SLOT] is the current slot) and EVIOCGMTSLOTS per axis of kMtAxes.
struct DeviceState {
  std::bitset<KEY_CNT> keys;
  std::array<std::int32_t, ABS_CNT> abs{};
  std::array<std::array<std::int32_t, kMaxDeviceSlots>, kMtAxisCount> slots{};
};

// How the device reports contacts.
enum class Protocol {
  None,         // no touch axes (a page-key device, or nothing folio uses)
  MultitouchB,  // ABS_MT_SLOT + ABS_MT_POSITION_X/Y (+ ABS_MT_TRACKING_ID): slots
  MultitouchA,  // ABS_MT_POSITION_X/Y without slots: the whole contact set each frame
  Single,       // ABS_X/ABS_Y with BTN_TOUCH, BTN_LEFT (absolute pointers) or ABS_PRESSURE
};

Protocol protocolOf(const DeviceCaps& caps);
const char* protocolName(Protocol p);  // "b", "a", "single", "none"
// KEY_PAGEDOWN/KEY_PAGEUP, KEY_NEXT/KEY_PREVIOUS or KEY_NEXTSONG/KEY_PREVIOUSSONG.
bool hasPageKeys(const DeviceCaps& caps);
// +1 for a key that turns a leaf forward, -1 back, 0 for any other code.
int pageKeyDirection(unsigned code);
// A laptop touchpad (INPUT_PROP_POINTER with BTN_TOOL_FINGER, not INPUT_PROP_DIRECT) or an
// accelerometer: device discovery skips them (an explicit --touch PATH does not).
bool isIndirectOrSensor(const DeviceCaps& caps);

// Names for messages and comments: "ABS_MT_POSITION_X", "BTN_TOUCH", ... ("" when unknown).
const char* eventTypeName(unsigned type);
const char* eventCodeName(unsigned type, unsigned code);

}  // namespace folio::platform::evdev
