#pragma once
// folio-touch's text form of touch events: a gesture script (src/input/gesture_script.h,
// `T_MS down|move|up SLOT X Y`) plus two lines of its own, so decode can print and synth can
// express everything the decoder emits:
//
//   T_MS cancel SLOT X Y     the contact in SLOT is gone without a release (a palm, an unplug)
//   T_MS key forward|back    a page key pressed
//
// A file with only down/move/up lines is a plain gesture script and parses with
// input::parseGestureText; these two extensions exist only here (src/input knows nothing of them).
#include <string>
#include <string_view>
#include <vector>

#include "input/touch_event.h"

namespace folio::platform::evdev {

struct ScriptEvent {
  input::TouchEvent event;
  int line = 0;  // in the script, for messages
};

// Throws folio::InputError (source:line) on anything parseGestureText rejects (cancel counts as
// the up that ends a contact) and on malformed key/cancel lines or times going backwards.
std::vector<ScriptEvent> parseTouchScript(std::string_view text, const std::string& source);

// One line with its "\n": T_MS with up to 3 decimals, X and Y with up to 6.
std::string formatTouchEvent(const input::TouchEvent& e);

}  // namespace folio::platform::evdev
