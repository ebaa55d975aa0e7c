#pragma once
// Gesture scripts: recorded touch input, one event a line: `T_MS down|move|up SLOT X Y`.
// T_MS: milliseconds from start (non-decreasing); SLOT: finger 0..9; X, Y: normalized screen
// coordinates in [0, 1], (0, 0) top left. `#` starts a comment; blank lines are ignored.
#include <string>
#include <string_view>
#include <vector>

#include "input/touch_event.h"

namespace folio::input {

// Parses a whole script. Throws folio::InputError (file:line) on: unknown event, slot out of
// range, non-finite or out-of-range numbers, times going backwards, move/up on a slot that is
// not down, down on a slot that is already down, trailing garbage.
std::vector<TouchEvent> parseGestureText(std::string_view text, const std::string& source_name);
std::vector<TouchEvent> loadGestureFile(const std::string& path);

}  // namespace folio::input
