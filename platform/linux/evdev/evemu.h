#pragma once
// The evemu text format (evemu-record / evemu-describe, file format 1.3; 1.0-1.2 read too):
//
//   # EVEMU 1.3                     comments start with '#'; blank lines are skipped
//   N: Atmel maXTouch Touchscreen   device name
//   I: 0018 0000 0000 0000          bus vendor product version (hex)
//   P: 02 00 00 00 00 00 00 00      INPUT_PROP_* bit mask, 8 hex bytes a line, lines continue it
//   B: 03 03 00 00 00 00 80 e0 0a   event type (hex), then 8 bytes of its code mask; the lines
//                                   of one type continue each other (type 00: the EV_SYN codes)
//   A: 35 0 799 0 0 0               EV_ABS code (hex) min max fuzz flat [resolution] (decimal;
//                                   files before 1.2 have no resolution)
//   L: 00 1 / S: 00 0               LED / switch state (read, ignored)
//   E: 0.054565 0003 0039 0008      SEC.USEC (6 digits) TYPE CODE (hex) VALUE (decimal)
//
// Description lines come before the first event; a description without events (evemu-describe
// output) is a valid recording of nothing. evemu-record's comment block "#     Event code 47
// (ABS_MT_SLOT)" / "#       Value      3" gives the axes' current values: the decoder starts in
// that slot. Anything else -- an unknown line, a malformed number, a code out of range, an
// EV_ABS bit without its A: line, a file that ends inside a frame (no SYN_REPORT after the last
// event) -- throws folio::InputError naming file:line.
#include <string>
#include <string_view>

#include "core/ini.h"
#include "platform/linux/evdev/evdev_types.h"

namespace folio::platform::evdev {

// Reads a recording as a stream: the description at construction, then one event per next().
// No allocation per event.
class EvemuReader {
 public:
  EvemuReader(std::string_view text, std::string source);
  const DeviceCaps& caps() const { return caps_; }
  // The next event; false at the end of the file. Throws InputError on a bad line.
  bool next(RawEvent& e);
  int line() const { return event_line_; }  // line of the event next() returned last
  const std::string& source() const { return source_; }

 private:
  bool fetch(std::string_view& line);  // the next line, comments and blank lines skipped
  void parseDescription();
  void parseEvent(std::string_view line, RawEvent& e);
  [[noreturn]] void fail(const std::string& what) const;

  ini::LineReader lines_;
  std::string source_;
  DeviceCaps caps_;
  std::string_view pending_;  // the first event line, read while parsing the description
  bool has_pending_ = false;
  int pending_line_ = 0;
  int event_line_ = 0;
  int current_line_ = 0;
  long long events_ = 0;
  bool last_was_report_ = true;
  int last_event_line_ = 0;
  // "# Event type N" / "# Event code N" / "# Value V" comments of the description.
  int comment_type_ = -1, comment_code_ = -1;
};

// The description of a file (its events, if any, are not read). Throws InputError.
DeviceCaps readEvemuDescription(const std::string& path);

// The description in evemu 1.3 form: a comment header (with the axes' current values) and the
// N/I/P/B/A lines, ready for E: lines to follow.
std::string evemuDescription(const DeviceCaps& caps);
// Appends one "E: SEC.USEC TYPE CODE VALUE\t# NAME VALUE" line (t_us must be >= 0).
void appendEvemuEvent(std::string& out, const RawEvent& e);

}  // namespace folio::platform::evdev
