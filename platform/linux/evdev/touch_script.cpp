// folio-touch scripts: gesture scripts (parsed by src/input's own parser) plus cancel and key lines.
#include "platform/linux/evdev/touch_script.h"

#include <cstdio>

#include "core/error.h"
#include "core/ini.h"
#include "input/gesture_script.h"

namespace folio::platform::evdev {
namespace {

using input::TouchEvent;
using input::TouchKind;

std::string_view firstField(std::string_view s, std::string_view& rest) {
  s = ini::trim(s);
  std::size_t end = 0;
  while (end < s.size() && !ini::isSpace(s[end])) ++end;
  rest = ini::trim(s.substr(end));
  return s.substr(0, end);
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

}  // namespace

std::vector<ScriptEvent> parseTouchScript(std::string_view text, const std::string& source) {
  struct Line {
    int number;
    bool key;
    TouchEvent key_event;
    bool cancel;
  };
  std::vector<Line> lines;
  std::string gesture_text;  // the same lines, key lines blanked and cancel read as up
  ini::LineReader reader(text, source);
  std::string_view line;
  while (reader.next(line)) {
    const int n = reader.lineNumber();
    const std::string_view content = line.substr(0, line.find('#'));
    std::string_view rest;
    const std::string_view t = firstField(content, rest);
    std::string_view args;
    const std::string_view kind = firstField(rest, args);
    if (t.empty()) {
      gesture_text += "\n";
      continue;
    }
    if (kind == "key") {
      TouchEvent e;
      std::string_view tail;
      const std::string_view dir = firstField(args, tail);
      if (!ini::parseDouble(t, e.t_ms) || e.t_ms < 0.0)
        throw InputError(source, n, "time must be a finite, non-negative number of milliseconds, got " + ini::quote(t));
      if (dir == "forward") e.kind = TouchKind::KeyForward;
      else if (dir == "back") e.kind = TouchKind::KeyBack;
      else throw InputError(source, n, "expected 'T_MS key forward|back', got " + ini::quote(ini::trim(line)));
      if (!tail.empty()) throw InputError(source, n, "trailing garbage " + ini::quote(tail));
      lines.push_back({n, true, e, false});
      gesture_text += "\n";
      continue;
    }
    const bool cancel = kind == "cancel";
    lines.push_back({n, false, {}, cancel});
    if (cancel) gesture_text += std::string(t) + " up " + std::string(args);
    else gesture_text += std::string(line);
    gesture_text += "\n";
  }
  const std::vector<TouchEvent> touches = input::parseGestureText(gesture_text, source);
  std::vector<ScriptEvent> out;
  out.reserve(lines.size());
  std::size_t next = 0;
  double last = 0.0;
  for (const Line& l : lines) {
    ScriptEvent s;
    s.line = l.number;
    if (l.key) {
      s.event = l.key_event;
    } else {
      s.event = touches.at(next++);
      if (l.cancel) s.event.kind = TouchKind::Cancel;
    }
    if (s.event.t_ms < last)
      throw InputError(source, l.number, "time goes backwards: " + ini::number(s.event.t_ms) + " ms after " +
                                              ini::number(last) + " ms");
    last = s.event.t_ms;
    out.push_back(s);
  }
  return out;
}

std::string formatTouchEvent(const TouchEvent& e) {
  const std::string t = fixed(e.t_ms, 3);
  switch (e.kind) {
    case TouchKind::KeyForward: return t + " key forward\n";
    case TouchKind::KeyBack: return t + " key back\n";
    default: break;
  }
  const char* kind = e.kind == TouchKind::Down ? "down"
                     : e.kind == TouchKind::Move ? "move"
                     : e.kind == TouchKind::Up  ? "up"
                                                : "cancel";
  return t + " " + kind + " " + std::to_string(e.slot) + " " + fixed(e.x, 6) + " " + fixed(e.y, 6) + "\n";
}

}  // namespace folio::platform::evdev
