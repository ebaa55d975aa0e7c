#pragma once
// A whole evemu recording through the device's decoder (what openRecording and folio-touch
// decode use).
#include <string>
#include <string_view>
#include <vector>

#include "input/touch_event.h"
#include "platform/linux/evdev/evdev_types.h"
#include "platform/linux/evdev/touch_input.h"

namespace folio::platform::evdev {

struct DecodedRecording {
  DeviceCaps caps;
  Protocol protocol = Protocol::None;
  std::vector<input::TouchEvent> events;  // t_ms from the recording's first event
  long long raw_events = 0;
  int dropped_sections = 0;  // SYN_DROPPED sections (a recording cannot resync: see the decoder)
};

// Throws folio::InputError naming source:line.
DecodedRecording decodeRecording(std::string_view text, const std::string& source,
                                 const PanelTransform& transform);

}  // namespace folio::platform::evdev
