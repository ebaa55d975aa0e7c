// Device classification and the few event names folio's messages and recordings print.
#include "platform/linux/evdev/evdev_types.h"

namespace folio::platform::evdev {

Protocol protocolOf(const DeviceCaps& c) {
  const bool mt = c.has(EV_ABS, ABS_MT_POSITION_X) && c.has(EV_ABS, ABS_MT_POSITION_Y);
  if (mt && c.has(EV_ABS, ABS_MT_SLOT)) return Protocol::MultitouchB;
  if (mt) return Protocol::MultitouchA;
  const bool st = c.has(EV_ABS, ABS_X) && c.has(EV_ABS, ABS_Y);
  if (st && (c.has(EV_KEY, BTN_TOUCH) || c.has(EV_KEY, BTN_LEFT) || c.has(EV_ABS, ABS_PRESSURE)))
    return Protocol::Single;
  return Protocol::None;
}

const char* protocolName(Protocol p) {
  switch (p) {
    case Protocol::MultitouchB: return "b";
    case Protocol::MultitouchA: return "a";
    case Protocol::Single: return "single";
    case Protocol::None: break;
  }
  return "none";
}

int pageKeyDirection(unsigned code) {
  switch (code) {
    case KEY_PAGEDOWN:
    case KEY_NEXT:
    case KEY_NEXTSONG: return 1;
    case KEY_PAGEUP:
    case KEY_PREVIOUS:
    case KEY_PREVIOUSSONG: return -1;
    default: return 0;
  }
}

bool hasPageKeys(const DeviceCaps& c) {
  for (unsigned code : {KEY_PAGEDOWN, KEY_PAGEUP, KEY_NEXT, KEY_PREVIOUS, KEY_NEXTSONG, KEY_PREVIOUSSONG})
    if (c.has(EV_KEY, code)) return true;
  return false;
}

bool isIndirectOrSensor(const DeviceCaps& c) {
  if (c.props.test(INPUT_PROP_ACCELEROMETER)) return true;
  return c.props.test(INPUT_PROP_POINTER) && !c.props.test(INPUT_PROP_DIRECT) &&
         c.has(EV_KEY, BTN_TOOL_FINGER);
}

const char* eventTypeName(unsigned type) {
  switch (type) {
    case EV_SYN: return "EV_SYN";
    case EV_KEY: return "EV_KEY";
    case EV_REL: return "EV_REL";
    case EV_ABS: return "EV_ABS";
    case EV_MSC: return "EV_MSC";
    case EV_SW: return "EV_SW";
    case EV_LED: return "EV_LED";
    case EV_SND: return "EV_SND";
    case EV_REP: return "EV_REP";
    case EV_FF: return "EV_FF";
    default: return "";
  }
}

const char* eventCodeName(unsigned type, unsigned code) {
  if (type == EV_SYN) {
    switch (code) {
      case SYN_REPORT: return "SYN_REPORT";
      case SYN_CONFIG: return "SYN_CONFIG";
      case SYN_MT_REPORT: return "SYN_MT_REPORT";
      case SYN_DROPPED: return "SYN_DROPPED";
      default: return "";
    }
  }
  if (type == EV_ABS) {
    switch (code) {
      case ABS_X: return "ABS_X";
      case ABS_Y: return "ABS_Y";
      case ABS_PRESSURE: return "ABS_PRESSURE";
      case ABS_DISTANCE: return "ABS_DISTANCE";
      case ABS_MT_SLOT: return "ABS_MT_SLOT";
      case ABS_MT_TOUCH_MAJOR: return "ABS_MT_TOUCH_MAJOR";
      case ABS_MT_TOUCH_MINOR: return "ABS_MT_TOUCH_MINOR";
      case ABS_MT_WIDTH_MAJOR: return "ABS_MT_WIDTH_MAJOR";
      case ABS_MT_ORIENTATION: return "ABS_MT_ORIENTATION";
      case ABS_MT_POSITION_X: return "ABS_MT_POSITION_X";
      case ABS_MT_POSITION_Y: return "ABS_MT_POSITION_Y";
      case ABS_MT_TOOL_TYPE: return "ABS_MT_TOOL_TYPE";
      case ABS_MT_TRACKING_ID: return "ABS_MT_TRACKING_ID";
      case ABS_MT_PRESSURE: return "ABS_MT_PRESSURE";
      case ABS_MT_DISTANCE: return "ABS_MT_DISTANCE";
      default: return "";
    }
  }
  if (type == EV_KEY) {
    switch (code) {
      case BTN_LEFT: return "BTN_LEFT";
      case BTN_RIGHT: return "BTN_RIGHT";
      case BTN_MIDDLE: return "BTN_MIDDLE";
      case BTN_TOOL_PEN: return "BTN_TOOL_PEN";
      case BTN_TOOL_RUBBER: return "BTN_TOOL_RUBBER";
      case BTN_TOOL_FINGER: return "BTN_TOOL_FINGER";
      case BTN_TOUCH: return "BTN_TOUCH";
      case BTN_STYLUS: return "BTN_STYLUS";
      case BTN_TOOL_DOUBLETAP: return "BTN_TOOL_DOUBLETAP";
      case KEY_PAGEUP: return "KEY_PAGEUP";
      case KEY_PAGEDOWN: return "KEY_PAGEDOWN";
      case KEY_NEXT: return "KEY_NEXT";
      case KEY_PREVIOUS: return "KEY_PREVIOUS";
      case KEY_NEXTSONG: return "KEY_NEXTSONG";
      case KEY_PREVIOUSSONG: return "KEY_PREVIOUSSONG";
      case KEY_POWER: return "KEY_POWER";
      default: return "";
    }
  }
  if (type == EV_MSC) {
    switch (code) {
      case MSC_SERIAL: return "MSC_SERIAL";
      case MSC_SCAN: return "MSC_SCAN";
      case MSC_TIMESTAMP: return "MSC_TIMESTAMP";
      default: return "";
    }
  }
  if (type == EV_REL) {
    switch (code) {
      case REL_X: return "REL_X";
      case REL_Y: return "REL_Y";
      case REL_WHEEL: return "REL_WHEEL";
      default: return "";
    }
  }
  return "";
}

}  // namespace folio::platform::evdev
