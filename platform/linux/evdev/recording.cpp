// evemu recordings -> touch events, through the same decoder a live device uses.
#include "platform/linux/evdev/recording.h"

#include "core/ini.h"
#include "platform/linux/evdev/evemu.h"
#include "platform/linux/evdev/touch_decoder.h"

namespace folio::platform::evdev {

DecodedRecording decodeRecording(std::string_view text, const std::string& source,
                                 const PanelTransform& transform) {
  EvemuReader reader(text, source);
  DecodedRecording out;
  out.caps = reader.caps();
  TouchDecoder decoder(out.caps, transform);
  out.protocol = decoder.protocol();
  RawEvent e;
  bool first = true;
  while (reader.next(e)) {
    if (first) {
      decoder.setOriginUs(e.t_us);  // t_ms from the first event
      first = false;
    }
    ++out.raw_events;
    for (const input::TouchEvent& t : decoder.feed(e)) out.events.push_back(t);
    if (decoder.takeResync()) ++out.dropped_sections;
  }
  return out;
}

}  // namespace folio::platform::evdev

namespace folio::platform {

std::unique_ptr<input::ReplayTouchSource> openRecording(const std::string& path,
                                                        const PanelTransform& transform) {
  const std::string text = ini::readTextFile(path);
  return std::make_unique<input::ReplayTouchSource>(evdev::decodeRecording(text, path, transform).events);
}

}  // namespace folio::platform
